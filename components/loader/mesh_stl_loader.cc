#include "components/loader/mesh_stl_loader.h"

#include <assimp/postprocess.h>

#include "components/loader/assimp_reader.h"

namespace haystack::components {

bool MeshSTLLoader::read(const std::string& path, MeshData& out, std::string& error) const {
  // Normals dropped first: per-facet normals would keep JoinIdenticalVertices from sharing.
  return readWithAssimp(path, aiProcess_DropNormals | aiProcess_JoinIdenticalVertices, out, error);
}

}  // namespace haystack::components
