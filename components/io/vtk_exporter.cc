#include "components/io/vtk_exporter.h"

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace haystack::components {

namespace {

MeshExporter::Defaults sofaDefaults() {
  MeshExporter::Defaults d;
  d.every = 0;
  d.edges = true;
  d.triangles = false;
  d.tetras = false;
  d.at_begin = false;
  d.numbered_in_order = true;
  return d;
}

bool endsWith(const std::string& text, const std::string& end) {
  return text.size() >= end.size() && text.compare(text.size() - end.size(), end.size(), end) == 0;
}

/// One array of point or cell data in the legacy format: VECTORS for 3 components, SCALARS for
/// 1 to 4, else a FIELD array.
void writeLegacyArray(std::ostream& out, const VtkPointArray& a) {
  const std::size_t tuples = a.values.size() / static_cast<std::size_t>(a.components);
  if (a.components == 3)
    out << "VECTORS " << a.name << " double\n";
  else if (a.components <= 4)
    out << "SCALARS " << a.name << " double " << a.components << "\nLOOKUP_TABLE default\n";
  else
    out << "FIELD FieldData 1\n" << a.name << ' ' << a.components << ' ' << tuples << " double\n";
  for (std::size_t t = 0; t < tuples; ++t) {
    for (int c = 0; c < a.components; ++c)
      out << (c ? " " : "") << a.values[t * static_cast<std::size_t>(a.components) + c];
    out << '\n';
  }
}

}  // namespace

VTKExporter::VTKExporter()
    : MeshExporter("output file name (see the file names above)", sofaDefaults()),
      xml_format_(this, "XMLformat", true, "", "write VTK XML .vtu files (else legacy ASCII .vtk)"),
      overwrite_(this, "overwrite", false, "",
                 "rewrite one file each time instead of numbering them") {}

std::string VTKExporter::fileName(int index) const {
  const std::string& name = *filename_;
  const std::string k = std::to_string(index);
  if (*xml_format_) {
    if (endsWith(name, ".vtu"))
      return *overwrite_ ? name : name.substr(0, name.size() - 4) + k + ".vtu";
    return name + (*overwrite_ ? "" : k) + ".vtu";
  }
  std::string base = name, extension = ".vtk";
  if (endsWith(name, ".vtk") || endsWith(name, ".vtu")) {
    extension = name.substr(name.size() - 4);
    base = name.substr(0, name.size() - 4);
  }
  return *overwrite_ ? base + extension : base + "_" + k + extension;
}

std::string VTKExporter::write(int index, double time) {
  const std::string path = fileName(index);
  return *xml_format_ ? writeXml(path, time) : writeLegacy(path, time);
}

std::string VTKExporter::writeXml(const std::string& path, double time) {
  const auto p = points();
  std::vector<double> xyz;
  xyz.reserve(3 * p.size());
  for (const auto& q : p) xyz.insert(xyz.end(), {q.x(), q.y(), q.z()});
  const Cells c = cells(p.size());
  std::ostringstream comment;
  comment << std::setprecision(17) << path << " t=" << time << " s";
  if (!writeVtuFile(path, comment.str(), xyz, c, pointData(p.size()), false,
                    cellData(c.types.size()))) {
    error(filename_, "cannot write \"" + path + "\"");
    return "";
  }
  return path;
}

std::string VTKExporter::writeLegacy(const std::string& path, double time) {
  std::ofstream out(path);
  if (!out) {
    error(filename_, "cannot write \"" + path + "\"");
    return "";
  }
  const auto p = points();
  out << "# vtk DataFile Version 3.0\n"
      << (mstate_ ? mstate_->path() : path) << " t=" << time
      << "\nASCII\nDATASET UNSTRUCTURED_GRID\n";
  out << "POINTS " << p.size() << " double\n" << std::setprecision(17);
  for (const auto& q : p) out << q.x() << ' ' << q.y() << ' ' << q.z() << '\n';
  const Cells c = cells(p.size());
  out << "CELLS " << c.types.size() << ' ' << c.connectivity.size() + c.types.size() << '\n';
  std::int64_t begin = 0;
  for (const std::int64_t end : c.offsets) {
    out << end - begin;
    for (std::int64_t i = begin; i < end; ++i) out << ' ' << c.connectivity[i];
    out << '\n';
    begin = end;
  }
  out << "CELL_TYPES " << c.types.size() << '\n';
  for (const std::uint8_t type : c.types) out << int(type) << '\n';
  std::vector<VtkPointArray> point_arrays = pointData(p.size());
  const bool named_velocity =
      std::any_of(point_arrays.begin(), point_arrays.end(),
                  [](const VtkPointArray& a) { return a.name == "velocity"; });
  if (!named_velocity && mstate_ && mstate_->derivDim() == 3 && mstate_->size() == p.size()) {
    const auto v = mstate_->deriv(DerivVec::kVelocity);
    point_arrays.insert(point_arrays.begin(),
                        {"velocity", 3, std::vector<double>(v.data(), v.data() + v.size())});
  }
  if (!point_arrays.empty()) {
    out << "POINT_DATA " << p.size() << '\n';
    for (const auto& a : point_arrays) writeLegacyArray(out, a);
  }
  const auto cell_arrays = cellData(c.types.size());
  if (!cell_arrays.empty()) {
    out << "CELL_DATA " << c.types.size() << '\n';
    for (const auto& a : cell_arrays) writeLegacyArray(out, a);
  }
  if (!out) {
    error(filename_, "failed writing \"" + path + "\"");
    return "";
  }
  return path;
}

}  // namespace haystack::components
