#include "components/io/vtu_file.h"

#include <cstring>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "framework/xml_writer.h"

namespace haystack::components {

namespace {

std::string base64(const std::string& bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const std::uint32_t v = (std::uint32_t(std::uint8_t(bytes[i])) << 16) |
                            (std::uint32_t(std::uint8_t(bytes[i + 1])) << 8) |
                            std::uint32_t(std::uint8_t(bytes[i + 2]));
    for (int s = 18; s >= 0; s -= 6) out.push_back(kAlphabet[(v >> s) & 63]);
  }
  if (i < bytes.size()) {
    std::uint32_t v = std::uint32_t(std::uint8_t(bytes[i])) << 16;
    if (i + 1 < bytes.size()) v |= std::uint32_t(std::uint8_t(bytes[i + 1])) << 8;
    out.push_back(kAlphabet[(v >> 18) & 63]);
    out.push_back(kAlphabet[(v >> 12) & 63]);
    out.push_back(i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63] : '=');
    out.push_back('=');
  }
  return out;
}

/// Appends `value` to `bytes`, little-endian, whatever the host's order.
template <class T>
void appendLittleEndian(std::string& bytes, T value) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &value, sizeof(T));
  for (std::size_t b = 0; b < sizeof(T); ++b) bytes.push_back(char((bits >> (8 * b)) & 0xFF));
}

/// One DataArray: VTK type name, name (none if empty), components, values.
template <class T>
void writeArray(XmlWriter& xml, const char* type, const std::string& name, int components,
                const std::vector<T>& values, bool binary) {
  XmlAttributes attributes{{"type", type}};
  if (!name.empty()) attributes.emplace_back("Name", name);
  if (components > 1) attributes.emplace_back("NumberOfComponents", std::to_string(components));
  attributes.emplace_back("format", binary ? "binary" : "ascii");
  xml.open("DataArray", attributes);
  if (binary) {
    std::string header, data;
    for (const T& v : values) appendLittleEndian(data, v);
    appendLittleEndian(header, std::uint64_t{data.size()});
    // Header and data encoded as two base64 streams, as VTK's own writer does.
    xml.text() << base64(header) << base64(data) << '\n';
  } else {
    // Twelve values a line (one empty line for no values).
    std::ostream& out = xml.text();
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (i % 12 != 0) {
        out << ' ';
      } else if (i > 0) {
        out << '\n';
        xml.text();  // the next line's indentation
      }
      if constexpr (sizeof(T) == 1)
        out << int(values[i]);
      else
        out << values[i];
    }
    out << '\n';
  }
  xml.close();
}

}  // namespace

bool writeVtuFile(const std::string& path, const std::string& comment,
                  const std::vector<double>& xyz, const VtkCells& cells,
                  const std::vector<VtkPointArray>& point_data, bool binary,
                  const std::vector<VtkPointArray>& cell_data) {
  std::ofstream out(path);
  if (!out) return false;
  out << std::setprecision(17);
  {
    XmlWriter xml(out);
    xml.comment(comment);
    xml.open("VTKFile", {{"type", "UnstructuredGrid"},
                         {"version", "1.0"},
                         {"byte_order", "LittleEndian"},
                         {"header_type", "UInt64"}});
    xml.open("UnstructuredGrid");
    xml.open("Piece", {{"NumberOfPoints", std::to_string(xyz.size() / 3)},
                       {"NumberOfCells", std::to_string(cells.types.size())}});
    auto writeData = [&](const std::vector<VtkPointArray>& arrays, const char* element) {
      if (arrays.empty()) return;
      XmlAttributes attributes;
      for (const auto& a : arrays)
        if (a.components == 3) {
          attributes.emplace_back("Vectors", a.name);
          break;
        }
      xml.open(element, attributes);
      for (const auto& a : arrays)
        writeArray(xml, "Float64", a.name, a.components, a.values, binary);
      xml.close();
    };
    writeData(point_data, "PointData");
    writeData(cell_data, "CellData");
    xml.open("Points");
    writeArray(xml, "Float64", "Points", 3, xyz, binary);
    xml.close();
    xml.open("Cells");
    writeArray(xml, "Int64", "connectivity", 1, cells.connectivity, binary);
    writeArray(xml, "Int64", "offsets", 1, cells.offsets, binary);
    writeArray(xml, "UInt8", "types", 1, cells.types, binary);
    xml.close();  // Cells
    xml.close();  // Piece
    xml.close();  // UnstructuredGrid
    xml.close();  // VTKFile
  }
  out.close();
  return static_cast<bool>(out);
}

bool writePvdFile(const std::string& path,
                  const std::vector<std::pair<double, std::string>>& series) {
  std::ostringstream text;
  {
    XmlWriter xml(text);
    xml.open("VTKFile",
             {{"type", "Collection"}, {"version", "0.1"}, {"byte_order", "LittleEndian"}});
    xml.open("Collection");
    for (const auto& [time, file] : series) {
      // 12 digits: times summed from dt read as written (0.04, not 0.039999999999999994).
      std::ostringstream timestep;
      timestep << std::setprecision(12) << time;
      xml.element("DataSet",
                  {{"timestep", timestep.str()}, {"group", ""}, {"part", "0"}, {"file", file}});
    }
    xml.close();
    xml.close();
  }
  std::ofstream out(path);
  out << text.str();
  out.close();
  return static_cast<bool>(out);
}

}  // namespace haystack::components
