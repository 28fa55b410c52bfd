#pragma once

#include <string>

#include "components/loader/mesh_loader.h"

namespace haystack::components {

/// Reads a Wavefront OBJ surface (.obj) through assimp, SOFA's MeshOBJLoader: faces of 3 vertices
/// → triangles, of 4 → quads (not triangulated), `l` segments → edges; normals, texture
/// coordinates and materials are ignored.
/// Vertex order: assimp does not keep the file's order. Vertices are welded by position and
/// numbered in the order the faces first use them, which is the file's order when faces use the
/// vertices in increasing order; vertices no face uses are dropped. Precision: single (assimp).
/// Faces of more than 4 vertices, degenerate faces and files without faces are errors.
class MeshOBJLoader : public MeshLoader {
 protected:
  bool read(const std::string& path, MeshData& out, std::string& error) const override;
  const char* formatKey() const override { return "obj"; }
};

}  // namespace haystack::components
