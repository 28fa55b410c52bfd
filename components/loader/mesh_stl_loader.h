#pragma once

#include <string>

#include "components/loader/mesh_loader.h"

namespace haystack::components {

/// Reads an STL surface (.stl, ASCII or binary) through assimp, SOFA's MeshSTLLoader. STL stores
/// each triangle with its own three vertices: they are joined by exact position, numbered in the
/// order the triangles first use them. The facet normals of the file are ignored (the vertex order
/// gives the orientation). Degenerate triangles and files without triangles are errors.
class MeshSTLLoader : public MeshLoader {
 protected:
  bool read(const std::string& path, MeshData& out, std::string& error) const override;
  const char* formatKey() const override { return "stl"; }
};

}  // namespace haystack::components
