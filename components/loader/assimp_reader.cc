#include "components/loader/assimp_reader.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <unordered_map>
#include <vector>

#include <assimp/scene.h>
#include <assimp/Importer.hpp>

namespace haystack::components {

namespace {

/// The bits of a single-precision position, +0 and -0 made equal.
struct PositionKey {
  std::array<std::uint32_t, 3> bits;
  bool operator==(const PositionKey& o) const { return bits == o.bits; }
};

struct PositionKeyHash {
  std::size_t operator()(const PositionKey& k) const {
    std::uint64_t h = 1469598103934665603ULL;
    for (std::uint32_t b : k.bits) h = (h ^ b) * 1099511628211ULL;
    return static_cast<std::size_t>(h);
  }
};

PositionKey keyOf(const aiVector3D& p) {
  PositionKey key{};
  const float values[3] = {p.x + 0.0f, p.y + 0.0f, p.z + 0.0f};  // + 0.0f turns -0 into +0
  for (int k = 0; k < 3; ++k) std::memcpy(&key.bits[k], &values[k], sizeof(float));
  return key;
}

/// How messages name a face: "face 3", and with several meshes (OBJ groups, STL solids),
/// "face 3 of mesh 'wall'".
std::string faceName(const aiScene& scene, unsigned int mesh_index, unsigned int face) {
  std::string text = "face " + std::to_string(face);
  if (scene.mNumMeshes > 1) {
    const std::string name = scene.mMeshes[mesh_index]->mName.C_Str();
    text += name.empty() ? " of mesh " + std::to_string(mesh_index) : " of mesh '" + name + "'";
  }
  return text;
}

/// Whether every face of every mesh names vertices its mesh has. Checked before assimp's
/// post-processing, which trusts the importers' indices (a PLY face naming vertex 10^9 made
/// JoinIdenticalVertices read far out of bounds).
bool checkFaceIndices(const aiScene& scene, const std::string& path, std::string& error) {
  for (unsigned int m = 0; m < scene.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[m];
    for (unsigned int f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      for (unsigned int k = 0; k < face.mNumIndices; ++k)
        if (face.mIndices[k] >= mesh.mNumVertices) {
          error = path + ": " + faceName(scene, m, f) + " refers to vertex " +
                  std::to_string(face.mIndices[k]) + ", but its mesh has " +
                  std::to_string(mesh.mNumVertices);
          return false;
        }
    }
  }
  return true;
}

std::string lowercase(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

/// Whether a file that assimp would read as PLY is one assimp 5.2 reads safely. Its line reader,
/// at a line end ('\r', '\f' or a NUL byte), skips to the next '\n' without looking where its
/// buffer ends, and its PLY importer never returns from a header without "end_header"; it sizes
/// its vertex and face arrays from the first such element and fills them from all (a heap
/// overflow). So: lines end with "\n" or "\r\n" (in the header, and in the data of an ASCII
/// file), "end_header" ends the header, each element is declared once, and faces and triangle
/// strips are not both there. Assimp reads as PLY a .ply file, and a file of an extension it does
/// not know (not .stl or .obj here) with "ply" in its first 200 bytes.
bool checkPlyFile(const std::string& path, std::string& error) {
  const std::string extension = lowercase(std::filesystem::path(path).extension().string());
  if (extension == ".stl" || extension == ".obj") return true;
  std::ifstream in(path, std::ios::binary);
  if (!in) return true;  // assimp says why
  std::string start(200, '\0');
  in.read(start.data(), static_cast<std::streamsize>(start.size()));
  start.resize(static_cast<std::size_t>(in.gcount()));
  if (extension != ".ply" && lowercase(start).find("ply") == std::string::npos) return true;
  in.clear();
  in.seekg(0);
  std::map<std::string, int> elements;  // lowercase name → line
  bool ascii = false, header = true;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const bool ended = !in.eof();  // by a '\n'
    if (!line.empty() && line.back() == '\r' && ended) line.pop_back();
    if (line.find_first_of(std::string("\r\f\0", 3)) != std::string::npos) {
      error = path + ":" + std::to_string(number) +
              ": a line break of the PLY file that is not \"\\n\" or \"\\r\\n\" (a lone "
              "carriage return, a form feed or a NUL byte)";
      return false;
    }
    if (!header) continue;  // the data of an ASCII file
    // Tokens as assimp splits them: at spaces and tabs.
    std::vector<std::string> words;
    for (std::size_t begin = line.find_first_not_of(" \t"); begin != std::string::npos;) {
      const std::size_t end = line.find_first_of(" \t", begin);
      words.push_back(line.substr(begin, end - begin));
      begin = line.find_first_not_of(" \t", end);
    }
    if (words.size() == 1 && words[0] == "end_header" && ended) {
      if (!ascii) return true;  // binary data follows
      header = false;
      continue;
    }
    if (words.size() < 2) continue;
    if (words[0] == "format") ascii = words[1] == "ascii";
    if (words[0] != "element") continue;
    const std::string name = lowercase(words[1]);
    const auto [previous, inserted] = elements.emplace(name, number);
    if (!inserted) {
      error = path + ":" + std::to_string(number) + ": PLY element '" + name +
              "' declared a second time (first at line " + std::to_string(previous->second) + ")";
      return false;
    }
    if (elements.count("face") && elements.count("tristrips")) {
      error = path + ":" + std::to_string(number) +
              ": PLY elements 'face' and 'tristrips' in one file are not supported";
      return false;
    }
  }
  if (!header) return true;
  error = path + ": not a PLY file: no line \"end_header\" ends its header";
  return false;
}

}  // namespace

bool readWithAssimp(const std::string& path, unsigned int post_processing, MeshData& out,
                    std::string& error, DegenerateFaces degenerate) {
  const bool strict = degenerate == DegenerateFaces::kReject;
  if (!checkPlyFile(path, error)) return false;
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, 0);
  if (!scene) {
    error = path + ": " + importer.GetErrorString();
    return false;
  }
  if (!checkFaceIndices(*scene, path, error)) return false;
  if (post_processing != 0) scene = importer.ApplyPostProcessing(post_processing);
  if (!scene) {
    error = path + ": " + importer.GetErrorString();
    return false;
  }
  std::unordered_map<PositionKey, Index, PositionKeyHash> welded;
  for (unsigned int m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh& mesh = *scene->mMeshes[m];
    std::array<Index, 4> v{};
    for (unsigned int f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      const unsigned int n = face.mNumIndices;
      auto where = [&] { return faceName(*scene, m, f); };
      if (n == 1) continue;  // points carry no connectivity
      if (n > 4) {
        error = path + ": " + where() + " has " + std::to_string(n) +
                " vertices; only triangles and quads are supported";
        return false;
      }
      for (unsigned int k = 0; k < n; ++k) {
        const unsigned int i = face.mIndices[k];
        if (i >= mesh.mNumVertices) {
          error = path + ": " + where() + " refers to vertex " + std::to_string(i) +
                  ", but its mesh has " + std::to_string(mesh.mNumVertices);
          return false;
        }
        const aiVector3D& p = mesh.mVertices[i];
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
          error = path + ": " + where() + " has a vertex whose coordinates are not finite numbers";
          return false;
        }
        auto [it, inserted] = welded.emplace(keyOf(p), static_cast<Index>(out.positions.size()));
        if (inserted) out.positions.emplace_back(p.x, p.y, p.z);
        v[k] = it->second;
      }
      for (unsigned int a = 0; a < n && strict; ++a)
        for (unsigned int b = a + 1; b < n; ++b)
          if (v[a] == v[b]) {
            error = path + ": " + where() + " is degenerate: its vertices " + std::to_string(a) +
                    " and " + std::to_string(b) + " are at the same position";
            return false;
          }
      if (n == 2) {
        out.edges.push_back({v[0], v[1]});
      } else if (n == 3) {
        const Vec3& p0 = out.positions[v[0]];
        if (strict &&
            (out.positions[v[1]] - p0).cross(out.positions[v[2]] - p0).squaredNorm() == 0) {
          error =
              path + ": " + where() + " is a triangle of zero area (its vertices are collinear)";
          return false;
        }
        out.triangles.push_back({v[0], v[1], v[2]});
      } else {
        out.quads.push_back({v[0], v[1], v[2], v[3]});
      }
    }
  }
  if (out.triangles.empty() && out.quads.empty() && out.edges.empty()) {
    error = path + ": the file has no triangles, quads or line segments";
    return false;
  }
  return true;
}

}  // namespace haystack::components
