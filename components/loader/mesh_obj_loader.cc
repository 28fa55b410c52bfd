#include "components/loader/mesh_obj_loader.h"

#include <assimp/postprocess.h>

#include "components/loader/assimp_reader.h"

namespace haystack::components {

bool MeshOBJLoader::read(const std::string& path, MeshData& out, std::string& error) const {
  // No triangulation, so that quads stay quads; vertices are welded by readWithAssimp.
  return readWithAssimp(path, aiProcess_JoinIdenticalVertices | aiProcess_DropNormals, out, error);
}

}  // namespace haystack::components
