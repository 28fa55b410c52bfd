#include "components/loader/vtk_legacy_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <vector>

#include "components/loader/mesh_text_cursor.h"
#include "components/loader/vtk_common.h"

namespace haystack::components {

namespace {

constexpr long long kMaxCount = std::numeric_limits<Index>::max();

std::string upper(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

std::string trimmed(std::string_view text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front())))
    text.remove_prefix(1);
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back())))
    text.remove_suffix(1);
  return std::string(text);
}

class VtkLegacyParser {
 public:
  VtkLegacyParser(std::string_view text, const std::string& label, MeshData& out)
      : cursor_(text, label), out_(out), text_size_(text.size()) {}

  void parse() {
    parseHeader();
    bool have_cells = false, have_types = false;
    VtkCellList cells;
    std::vector<VtkCellList> poly_cells;
    int cells_line = 0, types_line = 0;
    std::vector<int> types;
    std::vector<int> type_lines;
    while (!cursor_.atEnd()) {
      const std::string_view word = cursor_.token("a keyword");
      const std::string keyword = upper(word);
      if (keyword == "POINTS") {
        if (have_points_) cursor_.fail("a second POINTS section");
        readPoints();
      } else if (keyword == "CELLS" && unstructured_) {
        if (have_cells) cursor_.fail("a second CELLS section");
        cells_line = cursor_.line();
        cells = readCellList("CELLS", -1);
        have_cells = true;
      } else if (keyword == "CELL_TYPES" && unstructured_) {
        if (have_types) cursor_.fail("a second CELL_TYPES section");
        types_line = cursor_.line();
        const long long n = count("the number of cell types");
        std::vector<long long> values = readIntegers("int", n, "a cell type", &type_lines);
        types.assign(values.begin(), values.end());
        have_types = true;
      } else if (!unstructured_ && (keyword == "VERTICES" || keyword == "LINES" ||
                                    keyword == "POLYGONS" || keyword == "TRIANGLE_STRIPS")) {
        const int type = keyword == "VERTICES"   ? kVtkPolyVertex
                         : keyword == "LINES"    ? kVtkPolyLine
                         : keyword == "POLYGONS" ? kVtkPolygon
                                                 : kVtkTriangleStrip;
        poly_cells.push_back(readCellList(keyword, type));
      } else if (keyword == "METADATA") {
        skipMetadata();
      } else if (keyword == "FIELD") {
        skipField();
      } else if (keyword == "POINT_DATA" || keyword == "CELL_DATA") {
        break;  // attributes: not part of the mesh
      } else {
        cursor_.fail("unexpected keyword " + quotedToken(word) + " in DATASET " + dataset_);
      }
    }
    if (!have_points_) cursor_.fail("no POINTS section: the file has no points");
    if (unstructured_) {
      if (have_cells && !have_types) cursor_.failAt(cells_line, "CELLS without CELL_TYPES");
      if (have_types && !have_cells) cursor_.failAt(types_line, "CELL_TYPES without CELLS");
      if (have_cells) {
        if (types.size() != cells.size())
          cursor_.failAt(types_line, "CELL_TYPES lists " + std::to_string(types.size()) +
                                         (types.size() == 1 ? " type" : " types") +
                                         ", but CELLS has " + std::to_string(cells.size()) +
                                         (cells.size() == 1 ? " cell" : " cells"));
        cells.types = std::move(types);
        cells.type_lines = std::move(type_lines);
        append(cells, 0);
      }
    } else {
      std::size_t first = 0;
      for (const auto& list : poly_cells) {
        append(list, first);
        first += list.size();
      }
    }
  }

 private:
  void parseHeader() {
    const std::string_view first = cursor_.restOfLine();
    constexpr std::string_view kMagic = "# vtk DataFile Version";
    if (first.substr(0, kMagic.size()) != kMagic)
      cursor_.fail(
          "not a legacy VTK file: expected \"# vtk DataFile Version x.x\" on the first line");
    const std::string version = trimmed(first.substr(kMagic.size()));
    long long major = 0;
    if (!parseMeshInteger(version.substr(0, version.find('.')), major) || major < 1)
      cursor_.fail("expected a version number after \"# vtk DataFile Version\", got " +
                   quotedToken(version));
    if (major > 5)
      cursor_.fail("unsupported legacy VTK version " + version + " (supported: up to 5.1)");
    new_cells_ = major >= 5;
    if (cursor_.atEnd()) cursor_.fail("unexpected end of file: expected a title line");
    cursor_.restOfLine();  // title
    const std::string_view mode = cursor_.token("ASCII or BINARY");
    const std::string mode_upper = upper(mode);
    if (mode_upper == "BINARY") {
      binary_ = true;
    } else if (mode_upper != "ASCII") {
      cursor_.fail("expected ASCII or BINARY on the third line, got " + quotedToken(mode));
    }
    const std::string_view dataset = cursor_.token("DATASET");
    if (upper(dataset) != "DATASET") cursor_.fail("expected DATASET, got " + quotedToken(dataset));
    const std::string_view type = cursor_.token("a dataset type");
    dataset_ = upper(type);
    if (dataset_ == "UNSTRUCTURED_GRID") {
      unstructured_ = true;
    } else if (dataset_ != "POLYDATA") {
      cursor_.fail("DATASET " + std::string(type) +
                   " is not supported; expected UNSTRUCTURED_GRID or POLYDATA");
    }
  }

  /// A capacity for `n` ASCII values: no more than the text can hold (a wrong count must not
  /// allocate gigabytes before the parser finds the end of the file).
  std::size_t reserveSize(long long n) const {
    return static_cast<std::size_t>(std::min<long long>(n, static_cast<long long>(text_size_ / 2)));
  }

  long long count(const char* what) {
    return cursor_.integerIn(cursor_.token(what), 0, kMaxCount, what);
  }

  VtkScalarType scalarType(std::string_view name, std::string_view section) {
    VtkScalarType type;
    if (!vtkScalarType(name, type))
      cursor_.fail("unsupported data type " + quotedToken(name) + " for " + std::string(section));
    return type;
  }

  /// The bytes of `count` binary values of `type`, which start on the line after the header.
  const unsigned char* binaryBlock(const VtkScalarType& type, long long count,
                                   std::string_view section) {
    const int header_line = cursor_.line();
    cursor_.skipLineEnd();
    const std::size_t size = static_cast<std::size_t>(count) * type.size;
    if (cursor_.remaining() < size)
      cursor_.failAt(header_line, "unexpected end of file in " + std::string(section) +
                                      ": expected " + std::to_string(size) +
                                      " bytes of binary data, " +
                                      std::to_string(cursor_.remaining()) + " left");
    const std::string_view block = cursor_.bytes(size, section);
    return reinterpret_cast<const unsigned char*>(block.data());
  }

  void readPoints() {
    const long long n = count("the number of points");
    const std::string_view type_name = cursor_.token("the data type of POINTS");
    const VtkScalarType type = scalarType(type_name, "POINTS");
    const int header_line = cursor_.line();
    std::vector<double> values;
    if (binary_) {
      decodeVtkValues(binaryBlock(type, 3 * n, "POINTS"), type, true,
                      static_cast<std::size_t>(3 * n), values);
      for (std::size_t i = 0; i < values.size(); ++i)
        if (!std::isfinite(values[i]))
          cursor_.failAt(header_line, "coordinate " + std::to_string(i % 3) + " of point " +
                                          std::to_string(i / 3) + " is not a finite number");
    } else {
      values.reserve(reserveSize(3 * n));
      for (long long i = 0; i < 3 * n; ++i)
        values.push_back(cursor_.number(cursor_.token("a point coordinate"), "a point coordinate"));
    }
    out_.positions.resize(static_cast<std::size_t>(n));
    for (long long i = 0; i < n; ++i)
      out_.positions[i] = Vec3(values[3 * i], values[3 * i + 1], values[3 * i + 2]);
    have_points_ = true;
  }

  /// `n` integers of `type_name`; in ASCII files `lines` receives the line of each.
  std::vector<long long> readIntegers(std::string_view type_name, long long n, const char* what,
                                      std::vector<int>* lines) {
    std::vector<long long> values;
    if (binary_) {
      const VtkScalarType type = scalarType(type_name, what);
      if (type.is_float) cursor_.fail(std::string("expected an integer type for ") + what);
      const int line = cursor_.line();
      decodeVtkValues(binaryBlock(type, n, what), type, true, static_cast<std::size_t>(n), values);
      if (lines) lines->assign(static_cast<std::size_t>(n), line);
      return values;
    }
    values.reserve(reserveSize(n));
    if (lines) lines->reserve(reserveSize(n));
    for (long long i = 0; i < n; ++i) {
      values.push_back(cursor_.integer(cursor_.token(what), what));
      if (lines) lines->push_back(cursor_.line());
    }
    return values;
  }

  /// CELLS, or a POLYDATA list (`type` >= 0: all its cells have that type).
  VtkCellList readCellList(const std::string& section, int type) {
    const int header_line = cursor_.line();
    VtkCellList cells;
    const long long n = count("the number of cells");
    const long long size = count("the size of the cell list");
    cells.offsets.push_back(0);
    if (new_cells_) {
      // VTK 5: "n_offsets n_connectivity", then OFFSETS and CONNECTIVITY arrays.
      const std::string_view offsets_word = cursor_.token("OFFSETS");
      if (upper(offsets_word) != "OFFSETS")
        cursor_.fail("expected OFFSETS after " + section + ", got " + quotedToken(offsets_word));
      const std::string_view offsets_type = cursor_.token("the data type of OFFSETS");
      std::vector<long long> offsets = readIntegers(offsets_type, n, "an offset", nullptr);
      const std::string_view connectivity_word = cursor_.token("CONNECTIVITY");
      if (upper(connectivity_word) != "CONNECTIVITY")
        cursor_.fail("expected CONNECTIVITY, got " + quotedToken(connectivity_word));
      const std::string_view connectivity_type = cursor_.token("the data type of CONNECTIVITY");
      std::vector<int> lines;
      cells.connectivity = readIntegers(connectivity_type, size, "a point index", &lines);
      if (n > 0 && offsets[0] != 0)
        cursor_.failAt(header_line, section + ": the first offset is " +
                                        std::to_string(offsets[0]) + ", expected 0");
      const long long num_cells = n > 0 ? n - 1 : 0;
      for (long long c = 0; c < num_cells; ++c) {
        const long long begin = offsets[c], end = offsets[c + 1];
        if (end < begin || end > size)
          cursor_.failAt(header_line, section + ": offset " + std::to_string(c + 1) + " is " +
                                          std::to_string(end) + ", expected a value in [" +
                                          std::to_string(begin) + ", " + std::to_string(size) +
                                          "]");
        cells.offsets.push_back(end);
        cells.lines.push_back(begin < size ? lines[begin] : header_line);
      }
      if (n > 0 && offsets[num_cells] != size)
        cursor_.failAt(header_line, section + " declares " + std::to_string(size) +
                                        " point indices, but its offsets use " +
                                        std::to_string(offsets[num_cells]));
    } else {
      // "n size", then per cell: "k i_0 ... i_k-1"
      std::vector<int> lines;
      const std::vector<long long> data = readIntegers("int", size, "a cell list value", &lines);
      std::size_t pos = 0;
      cells.connectivity.reserve(data.size());
      for (long long c = 0; c < n; ++c) {
        if (pos >= data.size())
          cursor_.failAt(header_line, section + " declares " + std::to_string(n) + " cells in " +
                                          std::to_string(size) +
                                          " values, but the values end at cell " +
                                          std::to_string(c));
        const long long k = data[pos];
        if (k < 0 || static_cast<long long>(data.size() - pos - 1) < k)
          cursor_.failAt(lines[pos], "cell " + std::to_string(c) + " declares " +
                                         std::to_string(k) + " points, but " + section +
                                         " has only " + std::to_string(data.size() - pos - 1) +
                                         " values left");
        cells.lines.push_back(lines[pos]);
        cells.connectivity.insert(cells.connectivity.end(), data.begin() + pos + 1,
                                  data.begin() + pos + 1 + k);
        cells.offsets.push_back(cells.offsets.back() + k);
        pos += 1 + static_cast<std::size_t>(k);
      }
      if (pos != data.size())
        cursor_.failAt(header_line, section + " declares " + std::to_string(size) +
                                        " values, but its " + std::to_string(n) + " cells use " +
                                        std::to_string(pos));
    }
    if (type >= 0) {
      cells.types.assign(cells.lines.size(), type);
      cells.type_lines = cells.lines;
    }
    return cells;
  }

  /// After the METADATA keyword: the block ends with an empty line.
  void skipMetadata() {
    cursor_.restOfLine();
    cursor_.skipToBlankLine();
  }

  void skipField() {
    cursor_.token("the name of the FIELD");
    const long long arrays = count("the number of arrays");
    for (long long a = 0; a < arrays; ++a) {
      cursor_.token("an array name");
      const long long components = count("the number of components");
      const long long tuples = count("the number of tuples");
      const std::string_view type_name = cursor_.token("the data type of the array");
      if (components != 0 && tuples > std::numeric_limits<long long>::max() / 8 / components)
        cursor_.fail("the FIELD array is too large");
      const long long n = components * tuples;
      if (binary_) {
        binaryBlock(scalarType(type_name, "a FIELD array"), n, "a FIELD array");
      } else {
        for (long long i = 0; i < n; ++i) cursor_.token("a FIELD value");
      }
      if (upper(cursor_.peekToken()) == "METADATA") {
        cursor_.token("METADATA");
        skipMetadata();
      }
    }
  }

  void append(const VtkCellList& cells, std::size_t first_cell) {
    int line = 0;
    std::string error;
    if (!appendVtkCells(cells, static_cast<long long>(out_.positions.size()), 0, first_cell, out_,
                        line, error))
      cursor_.failAt(line, error);
  }

  MeshTextCursor cursor_;
  MeshData& out_;
  bool binary_ = false;
  bool new_cells_ = false;
  bool unstructured_ = false;
  bool have_points_ = false;
  std::string dataset_;
  std::size_t text_size_;
};

}  // namespace

void readVtkLegacy(std::string_view text, const std::string& label, MeshData& out) {
  VtkLegacyParser(text, label, out).parse();
}

}  // namespace haystack::components
