#pragma once

#include <string>

#include "components/loader/mesh_loader.h"

namespace haystack::components {

/// Reads a Wavefront OBJ surface (.obj) as SOFA's MeshOBJLoader does (readObjFile): the
/// vertices in the file's order, all of them (so that indices written against the file, e.g. a
/// FixedConstraint's, mean the same vertices), faces of 3 vertices as triangles, of 4 as quads
/// (two triangles with `triangulate`), of more as a fan of triangles, `l` lines as segments; in
/// double precision. With `handleSeams`, a vertex used with several texture coordinates or
/// normals becomes one vertex per pair (SOFA's seams) and unused vertices are dropped.
/// Materials, texture coordinates and normals are not output (no drawing here).
class MeshOBJLoader : public MeshLoader {
 protected:
  bool read(const std::string& path, MeshData& out, std::string& error) const override;
  const char* formatKey() const override { return "obj"; }
  std::string readVariant() const override;

 private:
  Data<bool> handle_seams_{this, "handleSeams", false, "",
                           "one vertex per (texture coordinate, normal) pair a position is used "
                           "with, as SOFA's seams; unused vertices dropped"};
};

}  // namespace haystack::components
