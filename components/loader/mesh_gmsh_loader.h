#pragma once

#include <string>

#include "components/loader/mesh_loader.h"

namespace haystack::components {

/// Reads a Gmsh mesh (.msh), SOFA's MeshGmshLoader.
///
/// Formats: MSH 4.1 ASCII (node tags may be sparse; physical tags from $Entities), MSH 2.x ASCII
/// (2.0, 2.1, 2.2) and the old MSH 1 format ($NOD ... $ENDNOD, $ELM ... $ENDELM) of SOFA's
/// example meshes. Node tags are mapped to 0-based indices in the order the nodes are written.
/// Elements: 1 line → edges, 2 triangle, 3 quadrangle, 4 tetrahedron, 5 hexahedron; 15 point is
/// ignored. Any other type (prisms, pyramids, second-order elements, ...) is an error naming the
/// type, as are
/// binary files and MSH 3 and 4.0. Sections other than nodes, elements and entities are skipped.
/// Physical and elementary tags per element are kept in meshData().
class MeshGmshLoader : public MeshLoader {
 protected:
  bool read(const std::string& path, MeshData& out, std::string& error) const override;
  const char* formatKey() const override { return "gmsh"; }
};

/// The parser of MeshGmshLoader, for tools that read a mesh without a scene. On failure returns
/// false with `error` a phrase naming `path` and the line.
bool readGmshFile(const std::string& path, MeshData& out, std::string& error);

}  // namespace haystack::components
