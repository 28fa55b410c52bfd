#include "components/io/vtu_file.h"

#include <cstring>
#include <fstream>
#include <iomanip>
#include <sstream>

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

/// One DataArray: VTK type name, components, values.
template <class T>
void writeArray(std::ostream& out, const char* type, const char* name, int components,
                const std::vector<T>& values, bool binary) {
  out << "        <DataArray type=\"" << type << "\"";
  if (name) out << " Name=\"" << name << "\"";
  if (components > 1) out << " NumberOfComponents=\"" << components << "\"";
  out << " format=\"" << (binary ? "binary" : "ascii") << "\">\n";
  if (binary) {
    std::string header, data;
    for (const T& v : values) appendLittleEndian(data, v);
    appendLittleEndian(header, std::uint64_t{data.size()});
    // Header and data encoded as two base64 streams, as VTK's own writer does.
    out << "          " << base64(header) << base64(data) << "\n";
  } else {
    out << "         ";
    for (std::size_t i = 0; i < values.size(); ++i) {
      out << ' ';
      if constexpr (sizeof(T) == 1)
        out << int(values[i]);
      else
        out << values[i];
      if (i % 12 == 11 && i + 1 < values.size()) out << "\n         ";
    }
    out << "\n";
  }
  out << "        </DataArray>\n";
}

std::string xmlEscape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '&')
      out += "&amp;";
    else if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '"')
      out += "&quot;";
    else
      out += c;
  }
  return out;
}

}  // namespace

bool writeVtuFile(const std::string& path, const std::string& comment,
                  const std::vector<double>& xyz, const VtkCells& cells,
                  const std::vector<VtkPointArray>& point_data, bool binary,
                  const std::vector<VtkPointArray>& cell_data) {
  std::ofstream out(path);
  if (!out) return false;
  out << std::setprecision(17);
  // "--" may not appear in an XML comment.
  std::string text = xmlEscape(comment);
  for (std::size_t at; (at = text.find("--")) != std::string::npos;) text.replace(at, 2, "- -");
  out << "<?xml version=\"1.0\"?>\n<!-- " << text << " -->\n"
      << "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
         "header_type=\"UInt64\">\n"
      << "  <UnstructuredGrid>\n"
      << "    <Piece NumberOfPoints=\"" << xyz.size() / 3 << "\" NumberOfCells=\""
      << cells.types.size() << "\">\n";
  auto writeData = [&](const std::vector<VtkPointArray>& arrays, const char* element) {
    if (arrays.empty()) return;
    out << "      <" << element;
    for (const auto& a : arrays)
      if (a.components == 3) {
        out << " Vectors=\"" << xmlEscape(a.name) << "\"";
        break;
      }
    out << ">\n";
    for (const auto& a : arrays)
      writeArray(out, "Float64", xmlEscape(a.name).c_str(), a.components, a.values, binary);
    out << "      </" << element << ">\n";
  };
  writeData(point_data, "PointData");
  writeData(cell_data, "CellData");
  out << "      <Points>\n";
  writeArray(out, "Float64", "Points", 3, xyz, binary);
  out << "      </Points>\n      <Cells>\n";
  writeArray(out, "Int64", "connectivity", 1, cells.connectivity, binary);
  writeArray(out, "Int64", "offsets", 1, cells.offsets, binary);
  writeArray(out, "UInt8", "types", 1, cells.types, binary);
  out << "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  out.close();
  return static_cast<bool>(out);
}

bool writePvdFile(const std::string& path,
                  const std::vector<std::pair<double, std::string>>& series) {
  std::ostringstream text;
  // 12 digits: times summed from dt read as written (0.04, not 0.039999999999999994).
  text << std::setprecision(12);
  text << "<?xml version=\"1.0\"?>\n"
       << "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
       << "  <Collection>\n";
  for (const auto& [time, file] : series)
    text << "    <DataSet timestep=\"" << time << "\" group=\"\" part=\"0\" file=\""
         << xmlEscape(file) << "\"/>\n";
  text << "  </Collection>\n</VTKFile>\n";
  std::ofstream out(path);
  out << text.str();
  out.close();
  return static_cast<bool>(out);
}

}  // namespace haystack::components
