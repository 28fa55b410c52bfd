#include "components/loader/vtk_xml_reader.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>
#include <vector>

#include <tinyxml2.h>

#include "components/loader/mesh_text_cursor.h"
#include "components/loader/vtk_common.h"

namespace haystack::components {

namespace {

using tinyxml2::XMLElement;

/// Decodes base64, skipping whitespace. Padding ends a chunk: writers may encode the header and
/// the data as two streams, one after the other. False at a character outside the alphabet.
bool decodeBase64(std::string_view text, std::string& out, char& bad) {
  out.clear();
  out.reserve(text.size() / 4 * 3);
  std::uint32_t acc = 0;
  int bits = 0;
  for (char c : text) {
    int v;
    if (c >= 'A' && c <= 'Z') {
      v = c - 'A';
    } else if (c >= 'a' && c <= 'z') {
      v = c - 'a' + 26;
    } else if (c >= '0' && c <= '9') {
      v = c - '0' + 52;
    } else if (c == '+') {
      v = 62;
    } else if (c == '/') {
      v = 63;
    } else if (c == '=') {
      acc = 0;
      bits = 0;
      continue;
    } else if (c == ' ' || c == '\n' || c == '\r' || c == '\t') {
      continue;
    } else {
      bad = c;
      return false;
    }
    acc = (acc << 6) | static_cast<std::uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<char>((acc >> bits) & 0xFF));
    }
  }
  return true;
}

class VtkXmlParser {
 public:
  VtkXmlParser(const std::string& label, MeshData& out) : label_(label), out_(out) {}

  void parse(std::string_view text) {
    tinyxml2::XMLDocument document;
    if (document.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS)
      failAt(document.ErrorLineNum(), std::string("malformed XML: ") + document.ErrorName());
    const XMLElement* root = document.RootElement();
    if (!root) failAt(1, "not a VTK XML file: no root element");
    if (std::string_view(root->Name()) != "VTKFile")
      failAt(root->GetLineNum(), std::string("not a VTK XML file: the root element is <") +
                                     root->Name() + ">, expected <VTKFile>");
    const char* type = root->Attribute("type");
    if (!type) failAt(root->GetLineNum(), "<VTKFile> has no type attribute");
    const std::string_view grid_type = type;
    if (grid_type != "UnstructuredGrid" && grid_type != "PolyData")
      failAt(root->GetLineNum(), "VTKFile type \"" + std::string(grid_type) +
                                     "\" is not supported; expected UnstructuredGrid (.vtu) or "
                                     "PolyData (.vtp)");
    if (const char* compressor = root->Attribute("compressor"); compressor && *compressor)
      failAt(root->GetLineNum(), "compressed data (" + std::string(compressor) +
                                     ") is not supported; write the file without compression");
    if (const char* order = root->Attribute("byte_order")) {
      if (std::string_view(order) == "BigEndian")
        big_endian_ = true;
      else if (std::string_view(order) != "LittleEndian")
        failAt(root->GetLineNum(),
               "expected byte_order LittleEndian or BigEndian, got \"" + std::string(order) + "\"");
    }
    if (const char* header = root->Attribute("header_type")) {
      if (std::string_view(header) == "UInt64")
        header_size_ = 8;
      else if (std::string_view(header) != "UInt32")
        failAt(root->GetLineNum(),
               "expected header_type UInt32 or UInt64, got \"" + std::string(header) + "\"");
    }
    const XMLElement* grid = root->FirstChildElement(type);
    if (!grid)
      failAt(root->GetLineNum(), "<VTKFile type=\"" + std::string(grid_type) + "\"> has no <" +
                                     std::string(grid_type) + "> element");
    const XMLElement* piece = grid->FirstChildElement("Piece");
    if (!piece) failAt(grid->GetLineNum(), "no <Piece> in <" + std::string(grid_type) + ">");
    for (; piece; piece = piece->NextSiblingElement("Piece")) {
      if (grid_type == "UnstructuredGrid")
        parseUnstructuredPiece(*piece);
      else
        parsePolyPiece(*piece);
    }
  }

 private:
  [[noreturn]] void failAt(int line, const std::string& message) const {
    throw MeshFileError(label_ + ":" + std::to_string(line) + ": " + message);
  }

  long long count(const XMLElement& element, const char* name) const {
    const char* value = element.Attribute(name);
    if (!value)
      failAt(element.GetLineNum(),
             "<" + std::string(element.Name()) + "> has no " + std::string(name) + " attribute");
    long long n = 0;
    if (!parseMeshInteger(value, n) || n < 0 || n > std::numeric_limits<Index>::max())
      failAt(element.GetLineNum(), "expected a non-negative integer for " + std::string(name) +
                                       ", got \"" + std::string(value) + "\"");
    return n;
  }

  static std::string arrayName(const XMLElement& array) {
    if (const char* name = array.Attribute("Name")) return "DataArray '" + std::string(name) + "'";
    const auto* parent = array.Parent() ? array.Parent()->ToElement() : nullptr;
    return parent ? "the DataArray in <" + std::string(parent->Name()) + ">"
                  : std::string("the DataArray");
  }

  /// The values of a DataArray; `lines` (if given) receives the line of each value.
  template <class T>
  std::vector<T> readArray(const XMLElement& array, std::vector<int>* lines) const {
    const std::string name = arrayName(array);
    const int line = array.GetLineNum();
    const char* type_name = array.Attribute("type");
    if (!type_name) failAt(line, name + " has no type attribute");
    VtkScalarType type;
    if (!vtkScalarType(type_name, type))
      failAt(line, name + " has unsupported type \"" + std::string(type_name) + "\"");
    if constexpr (std::is_integral_v<T>)
      if (type.is_float)
        failAt(line, name + " has type " + type_name + ", expected an integer type");
    const char* format_attribute = array.Attribute("format");
    const std::string_view format = format_attribute ? format_attribute : "ascii";
    const char* text = array.GetText();
    const std::string_view content = text ? text : "";
    std::vector<T> values;
    if (format == "ascii") {
      // tinyxml2 gives the line of the text's first non-blank character; the text itself keeps
      // the blank lines before it.
      int first_line = array.FirstChild() ? array.FirstChild()->GetLineNum() : line;
      for (char c : content) {
        if (c == '\n')
          --first_line;
        else if (c != ' ' && c != '\t' && c != '\r')
          break;
      }
      MeshTextCursor cursor(content, label_, first_line);
      const std::string what = "a value in " + name;
      while (!cursor.atEnd()) {
        const std::string_view token = cursor.token("a value");
        if constexpr (std::is_integral_v<T>)
          values.push_back(cursor.integer(token, what));
        else
          values.push_back(cursor.number(token, what));
        if (lines) lines->push_back(cursor.line());
      }
    } else if (format == "binary") {
      std::string bytes;
      char bad = 0;
      if (!decodeBase64(content, bytes, bad))
        failAt(line, name + ": invalid character '" + std::string(1, bad) + "' in base64 data");
      if (bytes.size() < header_size_)
        failAt(line, name + ": the binary data is shorter than its header");
      const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
      std::vector<long long> header;
      const VtkScalarType header_type{header_size_, false, false};
      decodeVtkValues(data, header_type, big_endian_, 1, header);
      const auto size = static_cast<std::size_t>(header[0]);
      if (header[0] < 0 || bytes.size() - header_size_ < size)
        failAt(line, name + ": the header announces " + std::to_string(header[0]) +
                         " bytes, but the data holds " +
                         std::to_string(bytes.size() - header_size_));
      if (size % type.size != 0)
        failAt(line, name + ": " + std::to_string(size) + " bytes is not a whole number of " +
                         type_name + " values");
      decodeVtkValues(data + header_size_, type, big_endian_, size / type.size, values);
      if (lines) lines->assign(values.size(), line);
    } else if (format == "appended") {
      failAt(line, name +
                       " uses format=\"appended\", which is not supported; write the file with "
                       "ascii or inline binary data");
    } else {
      failAt(line, name + ": expected format ascii or binary, got \"" + std::string(format) + "\"");
    }
    return values;
  }

  const XMLElement* namedArray(const XMLElement& parent, const char* name) const {
    for (const XMLElement* a = parent.FirstChildElement("DataArray"); a;
         a = a->NextSiblingElement("DataArray"))
      if (const char* n = a->Attribute("Name"); n && std::string_view(n) == name) return a;
    failAt(parent.GetLineNum(),
           "<" + std::string(parent.Name()) + "> has no DataArray named '" + name + "'");
  }

  void readPoints(const XMLElement& piece, long long n) {
    const XMLElement* points = piece.FirstChildElement("Points");
    if (!points) {
      if (n == 0) return;
      failAt(piece.GetLineNum(), "<Piece> has no <Points>");
    }
    const XMLElement* array = points->FirstChildElement("DataArray");
    if (!array) failAt(points->GetLineNum(), "<Points> has no DataArray");
    if (array->IntAttribute("NumberOfComponents", 1) != 3)
      failAt(array->GetLineNum(), "the points DataArray must have NumberOfComponents=\"3\"");
    const std::vector<double> values = readArray<double>(*array, nullptr);
    if (static_cast<long long>(values.size()) != 3 * n)
      failAt(array->GetLineNum(), "the points DataArray has " + std::to_string(values.size()) +
                                      " values, expected " + std::to_string(3 * n) + " for " +
                                      std::to_string(n) + " points");
    for (std::size_t i = 0; i < values.size(); ++i)
      if (!std::isfinite(values[i]))
        failAt(array->GetLineNum(), "coordinate " + std::to_string(i % 3) + " of point " +
                                        std::to_string(i / 3) + " is not a finite number");
    for (long long i = 0; i < n; ++i)
      out_.positions.emplace_back(values[3 * i], values[3 * i + 1], values[3 * i + 2]);
  }

  /// connectivity and offsets of `parent` (<Cells>, <Polys>, ...) holding `n` cells.
  VtkCellList readCells(const XMLElement& parent, long long n) const {
    const XMLElement& connectivity = *namedArray(parent, "connectivity");
    const XMLElement& offsets_array = *namedArray(parent, "offsets");
    VtkCellList cells;
    std::vector<int> lines;
    cells.connectivity = readArray<long long>(connectivity, &lines);
    const std::vector<long long> offsets = readArray<long long>(offsets_array, nullptr);
    const int offsets_line = offsets_array.GetLineNum();
    if (static_cast<long long>(offsets.size()) != n)
      failAt(offsets_line, "DataArray 'offsets' has " + std::to_string(offsets.size()) +
                               " values, expected " + std::to_string(n) + " (one per cell)");
    const auto size = static_cast<long long>(cells.connectivity.size());
    cells.offsets.push_back(0);
    for (long long c = 0; c < n; ++c) {
      const long long begin = cells.offsets.back(), end = offsets[c];
      if (end < begin || end > size)
        failAt(offsets_line, "offset " + std::to_string(c) + " is " + std::to_string(end) +
                                 ", expected a value in [" + std::to_string(begin) + ", " +
                                 std::to_string(size) + "]");
      cells.offsets.push_back(end);
      cells.lines.push_back(begin < size ? lines[begin] : connectivity.GetLineNum());
    }
    if (cells.offsets.back() != size)
      failAt(connectivity.GetLineNum(), "DataArray 'connectivity' has " + std::to_string(size) +
                                            " values, but the offsets use " +
                                            std::to_string(cells.offsets.back()));
    return cells;
  }

  void append(const VtkCellList& cells, long long num_points, Index first_point) {
    int line = 0;
    std::string error;
    if (!appendVtkCells(cells, num_points, first_point, cell_count_, out_, line, error))
      failAt(line, error);
    cell_count_ += cells.size();
  }

  void parseUnstructuredPiece(const XMLElement& piece) {
    const long long points = count(piece, "NumberOfPoints");
    const long long num_cells = count(piece, "NumberOfCells");
    const auto first_point = static_cast<Index>(out_.positions.size());
    readPoints(piece, points);
    const XMLElement* cells_element = piece.FirstChildElement("Cells");
    if (!cells_element) {
      if (num_cells == 0) return;
      failAt(piece.GetLineNum(), "<Piece> has no <Cells>");
    }
    VtkCellList cells = readCells(*cells_element, num_cells);
    const XMLElement& types_array = *namedArray(*cells_element, "types");
    const std::vector<long long> types = readArray<long long>(types_array, &cells.type_lines);
    if (static_cast<long long>(types.size()) != num_cells)
      failAt(types_array.GetLineNum(), "DataArray 'types' has " + std::to_string(types.size()) +
                                           " values, expected " + std::to_string(num_cells));
    cells.types.assign(types.begin(), types.end());
    append(cells, points, first_point);
  }

  void parsePolyPiece(const XMLElement& piece) {
    const long long points = count(piece, "NumberOfPoints");
    const auto first_point = static_cast<Index>(out_.positions.size());
    readPoints(piece, points);
    struct Kind {
      const char* element;
      const char* attribute;
      int type;
    };
    // VTK numbers the cells of PolyData in this order.
    static constexpr Kind kKinds[] = {{"Verts", "NumberOfVerts", kVtkPolyVertex},
                                      {"Lines", "NumberOfLines", kVtkPolyLine},
                                      {"Polys", "NumberOfPolys", kVtkPolygon},
                                      {"Strips", "NumberOfStrips", kVtkTriangleStrip}};
    for (const Kind& kind : kKinds) {
      const long long n = piece.Attribute(kind.attribute) ? count(piece, kind.attribute) : 0;
      const XMLElement* element = piece.FirstChildElement(kind.element);
      if (n == 0) continue;
      if (!element)
        failAt(piece.GetLineNum(), "<Piece> has " + std::string(kind.attribute) + "=\"" +
                                       std::to_string(n) + "\" but no <" + kind.element + ">");
      VtkCellList cells = readCells(*element, n);
      cells.types.assign(cells.size(), kind.type);
      cells.type_lines = cells.lines;
      append(cells, points, first_point);
    }
  }

  const std::string& label_;
  MeshData& out_;
  bool big_endian_ = false;
  std::size_t header_size_ = 4;
  std::size_t cell_count_ = 0;
};

}  // namespace

void readVtkXml(std::string_view text, const std::string& label, MeshData& out) {
  VtkXmlParser(label, out).parse(text);
}

}  // namespace haystack::components
