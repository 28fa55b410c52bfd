#pragma once

// VTK XML files: an UnstructuredGrid (.vtu) from points and cells, and the collection (.pvd) that
// makes ParaView play a series of them. Used by VTUExporter and `haystack replay`.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace haystack::components {

/// Cells in VTK's terms: point indices, the end of each cell in them, the VTK cell types (1
/// vertex, 3 line, 4 polyline, 5 triangle, 10 tetrahedron).
struct VtkCells {
  std::vector<std::int64_t> connectivity, offsets;
  std::vector<std::uint8_t> types;
};

/// Point data written with the points: a name, the number of components, the values.
struct VtkPointArray {
  std::string name;
  int components = 1;
  std::vector<double> values;
};

/// Writes `xyz` (3 per point, m) and `cells` as an UnstructuredGrid, with `comment` in an XML
/// comment; ascii with 17 digits (exact for doubles) or, with `binary`, inline base64
/// (uncompressed, little-endian, UInt64 headers). The first point array with 3 components is the
/// Vectors attribute; `cell_data` (one tuple per cell) likewise. Returns false when the file
/// cannot be written.
bool writeVtuFile(const std::string& path, const std::string& comment,
                  const std::vector<double>& xyz, const VtkCells& cells,
                  const std::vector<VtkPointArray>& point_data, bool binary,
                  const std::vector<VtkPointArray>& cell_data = {});

/// Writes a collection listing (time in s, file name relative to the .pvd) in order. Returns false
/// when the file cannot be written.
bool writePvdFile(const std::string& path,
                  const std::vector<std::pair<double, std::string>>& series);

}  // namespace haystack::components
