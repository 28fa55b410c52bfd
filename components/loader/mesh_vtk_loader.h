#pragma once

#include <string>

#include "components/loader/mesh_loader.h"

namespace haystack::components {

/// Reads a VTK mesh, SOFA's MeshVTKLoader. The format is recognised from the content:
/// - legacy .vtk (`# vtk DataFile Version x.x`), ASCII or BINARY, up to version 5.1:
///   DATASET UNSTRUCTURED_GRID or POLYDATA;
/// - XML .vtu (UnstructuredGrid) and .vtp (PolyData), DataArrays in ascii or inline base64
///   binary, uncompressed.
/// Cells: 3 line and 4 poly-line → edges, 5 triangle, 6 triangle strip → triangles, 7 polygon of
/// 3 or 4 points, 8 pixel and 9 quad → quads, 10 tetrahedron; 1 vertex and 2 poly-vertex are
/// ignored; any other type (hexahedra, wedges, quadratic cells, ...) is an error. Point and cell
/// data are ignored.
class MeshVTKLoader : public MeshLoader {
 protected:
  bool read(const std::string& path, MeshData& out, std::string& error) const override;
  const char* formatKey() const override { return "vtk"; }
};

/// The reader of MeshVTKLoader (format from the content, as above), for tools that read a mesh
/// without a scene. On failure returns false with `error` a phrase naming `path`.
bool readVtkFile(const std::string& path, MeshData& out, std::string& error);

}  // namespace haystack::components
