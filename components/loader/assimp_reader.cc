#include "components/loader/assimp_reader.h"

#include <array>
#include <cmath>
#include <cstring>
#include <unordered_map>

#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include "components/loader/ply_check.h"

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

}  // namespace

bool readWithAssimp(const std::string& path, unsigned int post_processing, MeshData& out,
                    std::string& error, DegenerateFaces degenerate) {
  const bool strict = degenerate == DegenerateFaces::kReject;
  if (!checkPlyForAssimp(path, error)) return false;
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
