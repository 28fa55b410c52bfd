#include "components/io/vtk_exporter.h"

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iomanip>

namespace haystack::components {

VTKExporter::VTKExporter() : MeshExporter("path prefix of the files written") {}

std::string VTKExporter::write(int index, double time) {
  char suffix[32];
  std::snprintf(suffix, sizeof(suffix), "_%05d.vtk", index);
  const std::string path = *filename_ + suffix;
  std::ofstream out(path);
  if (!out) {
    error(filename_, "cannot write \"" + path + "\"");
    return "";
  }
  const auto points = mstate_->points();
  out << "# vtk DataFile Version 3.0\n"
      << mstate_->path() << " t=" << time << "\nASCII\nDATASET UNSTRUCTURED_GRID\n";
  out << "POINTS " << points.size() << " double\n" << std::setprecision(17);
  for (const auto& p : points) out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  const Cells c = cells(points.size());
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
  if (mstate_->derivDim() == 3) {
    const auto v = mstate_->deriv(DerivVec::kVelocity);
    out << "POINT_DATA " << points.size() << "\nVECTORS velocity double\n";
    for (std::size_t i = 0; i < points.size(); ++i)
      out << v[3 * i] << ' ' << v[3 * i + 1] << ' ' << v[3 * i + 2] << '\n';
  }
  if (!out) {
    error(filename_, "failed writing \"" + path + "\"");
    return "";
  }
  return path;
}

}  // namespace haystack::components
