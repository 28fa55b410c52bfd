#pragma once

#include <string>
#include <string_view>

#include "components/loader/mesh_data.h"

namespace haystack::components {

/// Reads a legacy VTK file (.vtk), ASCII or BINARY (big-endian, as the format defines), versions
/// up to 5.1 (CELLS with OFFSETS and CONNECTIVITY arrays). DATASET UNSTRUCTURED_GRID (POINTS,
/// CELLS, CELL_TYPES) and POLYDATA (POINTS, VERTICES, LINES, POLYGONS, TRIANGLE_STRIPS); FIELD and
/// METADATA blocks are skipped, POINT_DATA and CELL_DATA and what follows are ignored.
/// Throws MeshFileError naming `label` and the line.
void readVtkLegacy(std::string_view text, const std::string& label, MeshData& out);

}  // namespace haystack::components
