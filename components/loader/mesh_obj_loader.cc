#include "components/loader/mesh_obj_loader.h"

#include "components/loader/obj_reader.h"

namespace haystack::components {

bool MeshOBJLoader::read(const std::string& path, MeshData& out, std::string& error) const {
  ObjReadOptions options;
  options.handle_seams = *handle_seams_;
  options.triangulate = *triangulate_;
  return readObjFile(path, options, out, error);
}

std::string MeshOBJLoader::readVariant() const {
  return std::string(*handle_seams_ ? "-seams" : "") + (*triangulate_ ? "-triangulated" : "");
}

}  // namespace haystack::components
