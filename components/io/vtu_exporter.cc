#include "components/io/vtu_exporter.h"

#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "components/io/vtu_file.h"

namespace haystack::components {

VTUExporter::VTUExporter()
    : MeshExporter("path prefix of the files written: <prefix>_<step>.vtu and <prefix>.pvd",
                   Defaults{}),
      binary_(this, "binary", false, "",
              "inline base64 binary DataArrays (smaller) instead of ascii") {}

std::string VTUExporter::write(int index, double time) {
  char suffix[32];
  std::snprintf(suffix, sizeof(suffix), "_%05d.vtu", index);
  const std::string path = *filename_ + suffix;
  const auto points = MeshExporter::points();
  std::vector<double> coordinates;
  coordinates.reserve(3 * points.size());
  for (const auto& p : points) coordinates.insert(coordinates.end(), {p.x(), p.y(), p.z()});
  std::vector<VtkPointArray> point_data;
  if (mstate_ && mstate_->derivDim() == 3 && mstate_->size() == points.size()) {
    const auto v = mstate_->deriv(DerivVec::kVelocity);
    point_data.push_back({"velocity", 3, std::vector<double>(v.data(), v.data() + v.size())});
  }
  for (auto& a : pointData(points.size())) point_data.push_back(std::move(a));
  const Cells c = cells(points.size());
  std::ostringstream comment;
  comment << std::setprecision(17) << (mstate_ ? mstate_->path() : path) << " t=" << time << " s";
  if (!writeVtuFile(path, comment.str(), coordinates, c, point_data, *binary_,
                    cellData(c.types.size()))) {
    error(filename_, "cannot write \"" + path + "\"");
    return "";
  }
  series_.emplace_back(time, std::filesystem::path(path).filename().string());
  if (!writePvd()) return "";
  return path;
}

void VTUExporter::saveState(StateArchive& out) const {
  MeshExporter::saveState(out);
  out.save(series_);
}

void VTUExporter::restoreState(const StateArchive& in) {
  MeshExporter::restoreState(in);
  in.restore(series_);
  if (pvd_written_) writePvd();
}

bool VTUExporter::writePvd() {
  const std::string path = *filename_ + ".pvd";
  if (!writePvdFile(path, series_)) {
    error(filename_, "cannot write \"" + path + "\"");
    return false;
  }
  pvd_written_ = true;
  return true;
}

}  // namespace haystack::components
