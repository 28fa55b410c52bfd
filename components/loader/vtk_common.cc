#include "components/loader/vtk_common.h"

#include <map>

namespace haystack::components {

namespace {

const char* typeName(int type) {
  static const std::map<int, const char*> kNames = {
      {1, "vertex"},
      {2, "poly-vertex"},
      {3, "line"},
      {4, "poly-line"},
      {5, "triangle"},
      {6, "triangle strip"},
      {7, "polygon"},
      {8, "pixel"},
      {9, "quad"},
      {10, "tetrahedron"},
      {11, "voxel"},
      {12, "hexahedron"},
      {13, "wedge"},
      {14, "pyramid"},
      {15, "pentagonal prism"},
      {16, "hexagonal prism"},
      {21, "quadratic edge"},
      {22, "quadratic triangle"},
      {23, "quadratic quad"},
      {24, "quadratic tetrahedron"},
      {25, "quadratic hexahedron"},
      {42, "polyhedron"},
  };
  auto it = kNames.find(type);
  return it == kNames.end() ? nullptr : it->second;
}

std::string describeType(int type) {
  const char* name = typeName(type);
  return "type " + std::to_string(type) + (name ? std::string(" (") + name + ")" : std::string());
}

}  // namespace

bool vtkScalarType(std::string_view name, VtkScalarType& out) {
  struct Entry {
    std::string_view name;
    VtkScalarType type;
  };
  static constexpr Entry kTypes[] = {
      {"float", {4, true, true}},          {"double", {8, true, true}},
      {"char", {1, false, true}},          {"unsigned_char", {1, false, false}},
      {"short", {2, false, true}},         {"unsigned_short", {2, false, false}},
      {"int", {4, false, true}},           {"unsigned_int", {4, false, false}},
      {"vtktypeint8", {1, false, true}},   {"vtktypeuint8", {1, false, false}},
      {"vtktypeint16", {2, false, true}},  {"vtktypeuint16", {2, false, false}},
      {"vtktypeint32", {4, false, true}},  {"vtktypeuint32", {4, false, false}},
      {"vtktypeint64", {8, false, true}},  {"vtktypeuint64", {8, false, false}},
      {"vtktypefloat32", {4, true, true}}, {"vtktypefloat64", {8, true, true}},
      {"Float32", {4, true, true}},        {"Float64", {8, true, true}},
      {"Int8", {1, false, true}},          {"UInt8", {1, false, false}},
      {"Int16", {2, false, true}},         {"UInt16", {2, false, false}},
      {"Int32", {4, false, true}},         {"UInt32", {4, false, false}},
      {"Int64", {8, false, true}},         {"UInt64", {8, false, false}},
  };
  for (const auto& entry : kTypes)
    if (entry.name == name) {
      out = entry.type;
      return true;
    }
  return false;
}

bool appendVtkCells(const VtkCellList& cells, long long num_points, Index first_point,
                    std::size_t first_cell, MeshData& out, int& line, std::string& error) {
  std::vector<Index> v;
  for (std::size_t c = 0; c < cells.size(); ++c) {
    line = cells.lines[c];
    auto cell = [&] { return "cell " + std::to_string(first_cell + c); };
    const long long begin = cells.offsets[c];
    const long long end = cells.offsets[c + 1];
    const auto n = static_cast<std::size_t>(end - begin);
    v.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      const long long p = cells.connectivity[static_cast<std::size_t>(begin) + k];
      if (p < 0 || p >= num_points) {
        error = cell() + " refers to point " + std::to_string(p) + ", but there are " +
                std::to_string(num_points) + " points";
        return false;
      }
      v[k] = static_cast<Index>(p) + first_point;
    }
    const int type = cells.types[c];
    auto expect = [&](std::size_t count) {
      if (n == count) return true;
      error = cell() + " of " + describeType(type) + " has " + std::to_string(n) +
              " points, expected " + std::to_string(count);
      return false;
    };
    auto atLeast = [&](std::size_t count) {
      if (n >= count) return true;
      error = cell() + " of " + describeType(type) + " has " + std::to_string(n) +
              " points, expected at least " + std::to_string(count);
      return false;
    };
    switch (type) {
      case kVtkVertex:
        if (!expect(1)) return false;
        break;
      case kVtkPolyVertex:
        break;
      case kVtkLine:
        if (!expect(2)) return false;
        out.edges.push_back({v[0], v[1]});
        break;
      case kVtkPolyLine:
        if (!atLeast(2)) return false;
        for (std::size_t k = 0; k + 1 < n; ++k) out.edges.push_back({v[k], v[k + 1]});
        break;
      case kVtkTriangle:
        if (!expect(3)) return false;
        out.triangles.push_back({v[0], v[1], v[2]});
        break;
      case kVtkTriangleStrip:
        if (!atLeast(3)) return false;
        for (std::size_t k = 0; k + 2 < n; ++k) {
          if (k % 2 == 0)
            out.triangles.push_back({v[k], v[k + 1], v[k + 2]});
          else
            out.triangles.push_back({v[k + 1], v[k], v[k + 2]});
        }
        break;
      case kVtkPolygon:
        if (n == 3) {
          out.triangles.push_back({v[0], v[1], v[2]});
        } else if (n == 4) {
          out.quads.push_back({v[0], v[1], v[2], v[3]});
        } else {
          error = cell() + " is a polygon with " + std::to_string(n) +
                  " points; only polygons with 3 or 4 points are supported";
          return false;
        }
        break;
      case kVtkPixel:
        if (!expect(4)) return false;
        out.quads.push_back({v[0], v[1], v[3], v[2]});
        break;
      case kVtkQuad:
        if (!expect(4)) return false;
        out.quads.push_back({v[0], v[1], v[2], v[3]});
        break;
      case kVtkTetra:
        if (!expect(4)) return false;
        out.tetrahedra.push_back({v[0], v[1], v[2], v[3]});
        break;
      case kVtkVoxel:
        if (!expect(8)) return false;
        out.hexahedra.push_back({v[0], v[1], v[3], v[2], v[4], v[5], v[7], v[6]});
        break;
      case kVtkHexahedron:
        if (!expect(8)) return false;
        out.hexahedra.push_back({v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]});
        break;
      default:
        line = cells.type_lines[c];
        error = cell() + " has cell " + describeType(type) +
                ", which is not supported; supported: 1 (vertex, ignored), 2 (poly-vertex, "
                "ignored), 3 (line), 4 (poly-line), 5 (triangle), 6 (triangle strip), 7 (polygon "
                "of 3 or 4 points), 8 (pixel), 9 (quad), 10 (tetrahedron), 11 (voxel), 12 "
                "(hexahedron)";
        return false;
    }
  }
  return true;
}

}  // namespace haystack::components
