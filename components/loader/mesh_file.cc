#include "components/loader/mesh_file.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <system_error>

#include <assimp/postprocess.h>

#include "components/loader/assimp_reader.h"
#include "components/loader/mesh_gmsh_loader.h"
#include "components/loader/mesh_vtk_loader.h"
#include "components/loader/obj_reader.h"
#include "framework/node.h"
#include "framework/resource_cache.h"

namespace haystack::components {

namespace {

template <std::size_t N>
bool checkIndices(const std::vector<std::array<Index, N>>& elements, std::size_t num_vertices,
                  const char* kind, const std::string& path, std::string& error) {
  for (std::size_t i = 0; i < elements.size(); ++i)
    for (Index v : elements[i])
      if (v >= num_vertices) {
        error = path + ": " + kind + " " + std::to_string(i) + " refers to vertex " +
                std::to_string(v) + ", but the mesh has " + std::to_string(num_vertices) +
                " vertices";
        return false;
      }
  return true;
}

bool checkMesh(const MeshData& mesh, const std::string& path, std::string& error) {
  if (mesh.positions.empty()) {
    error = path + ": the mesh has no vertices";
    return false;
  }
  const std::size_t n = mesh.positions.size();
  return checkIndices(mesh.edges, n, "edge", path, error) &&
         checkIndices(mesh.triangles, n, "triangle", path, error) &&
         checkIndices(mesh.quads, n, "quad", path, error) &&
         checkIndices(mesh.tetrahedra, n, "tetrahedron", path, error) &&
         checkIndices(mesh.hexahedra, n, "hexahedron", path, error);
}

}  // namespace

std::shared_ptr<const MeshData> readMeshShared(Node* node, const std::string& path,
                                               const std::string& variant, const MeshReader& reader,
                                               std::string& error) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  const auto mtime = fs::last_write_time(path, ec).time_since_epoch().count();
  const std::string absolute = fs::absolute(path, ec).lexically_normal().string();
  const std::string key =
      "mesh:" + variant + ":" + absolute + ":" + std::to_string(size) + ":" + std::to_string(mtime);
  auto make = [&]() -> std::shared_ptr<const MeshData> {
    auto data = std::make_shared<MeshData>();
    if (!reader(path, *data, error) || !checkMesh(*data, path, error)) return nullptr;
    return data;
  };
  return node ? node->resources().getOrMake<MeshData>(key, make) : make();
}

MeshReader meshReaderFor(const std::string& path, std::string& supported) {
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  supported = ".obj, .msh, .vtk, .vtu, .vtp, .stl";
  if (extension == ".obj")
    return [](const std::string& p, MeshData& out, std::string& error) {
      return readObjFile(p, ObjReadOptions{}, out, error);
    };
  if (extension == ".msh") return readGmshFile;
  if (extension == ".vtk" || extension == ".vtu" || extension == ".vtp") return readVtkFile;
  if (extension == ".stl")
    return [](const std::string& p, MeshData& out, std::string& error) {
      return readWithAssimp(p, aiProcess_DropNormals | aiProcess_JoinIdenticalVertices, out, error);
    };
  return nullptr;
}

}  // namespace haystack::components
