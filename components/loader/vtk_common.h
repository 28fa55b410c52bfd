#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "components/loader/mesh_data.h"

namespace haystack::components {

/// VTK cell type numbers (vtkCellType.h) that the VTK readers convert.
enum VtkCellType : int {
  kVtkVertex = 1,         // ignored
  kVtkPolyVertex = 2,     // ignored
  kVtkLine = 3,           // → 1 edge
  kVtkPolyLine = 4,       // n points → n-1 edges
  kVtkTriangle = 5,       // → 1 triangle
  kVtkTriangleStrip = 6,  // n points → n-2 triangles, orientation alternating as VTK defines
  kVtkPolygon = 7,        // 3 points → triangle, 4 → quad; more is an error
  kVtkPixel = 8,          // → quad, reordered (pixel order 0 1 3 2)
  kVtkQuad = 9,           // → 1 quad
  kVtkTetra = 10,         // → 1 tetrahedron
  kVtkVoxel = 11,         // → 1 hexahedron, reordered (voxel order 0 1 3 2 4 5 7 6)
  kVtkHexahedron = 12,    // → 1 hexahedron
};

/// Cells as flat arrays: cell i uses connectivity[offsets[i] .. offsets[i+1]).
struct VtkCellList {
  std::vector<long long> offsets;       // (n + 1), offsets[0] = 0
  std::vector<long long> connectivity;  // point indices, 0-based within the piece
  std::vector<int> types;               // (n) VTK cell types
  std::vector<int> lines;               // (n) line of each cell's points in the file
  std::vector<int> type_lines;          // (n) line of each cell's type in the file
  std::size_t size() const { return offsets.empty() ? 0 : offsets.size() - 1; }
};

/// Appends the cells of `cells` to `out`, their point indices shifted by `first_point`; the indices
/// must be < `num_points` (the number of points of the piece). On error returns false with `line`
/// the line to report and `error` a phrase such as `cell 3 refers to point 9, but there are 8
/// points`; cells are numbered from `first_cell`.
bool appendVtkCells(const VtkCellList& cells, long long num_points, Index first_point,
                    std::size_t first_cell, MeshData& out, int& line, std::string& error);

/// A scalar type of VTK data arrays.
struct VtkScalarType {
  std::size_t size = 0;  // bytes per value
  bool is_float = false;
  bool is_signed = true;
};

/// The type named `name`: legacy names ("float", "double", "int", "unsigned_int", "short",
/// "unsigned_char", "vtktypeint64", ...) and XML names ("Float32", "Int64", "UInt8", ...).
/// False for names of other or platform-dependent types ("long", "vtkIdType").
bool vtkScalarType(std::string_view name, VtkScalarType& out);

/// Decodes `count` values of `type` stored at `data` in the given byte order, appending them to
/// `out` (as double or long long).
template <class T>
void decodeVtkValues(const unsigned char* data, const VtkScalarType& type, bool big_endian,
                     std::size_t count, std::vector<T>& out) {
  out.reserve(out.size() + count);
  for (std::size_t i = 0; i < count; ++i, data += type.size) {
    std::uint64_t bits = 0;
    for (std::size_t b = 0; b < type.size; ++b) {
      const std::size_t shift = big_endian ? (type.size - 1 - b) : b;
      bits |= static_cast<std::uint64_t>(data[b]) << (8 * shift);
    }
    if (type.is_float && type.size == 4) {
      float f;
      const auto u = static_cast<std::uint32_t>(bits);
      std::memcpy(&f, &u, 4);
      out.push_back(static_cast<T>(f));
    } else if (type.is_float) {
      double d;
      std::memcpy(&d, &bits, 8);
      out.push_back(static_cast<T>(d));
    } else if (type.is_signed && type.size < 8) {
      // sign-extend
      const std::uint64_t sign = std::uint64_t{1} << (8 * type.size - 1);
      out.push_back(static_cast<T>(static_cast<std::int64_t>((bits ^ sign) - sign)));
    } else {
      out.push_back(static_cast<T>(static_cast<std::int64_t>(bits)));
    }
  }
}

}  // namespace haystack::components
