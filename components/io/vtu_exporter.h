#pragma once

#include <string>
#include <utility>
#include <vector>

#include "components/io/mesh_exporter.h"

namespace haystack::components {

/// Writes the node's mechanical object, with the cells of the node's topology (edges, triangles,
/// tetrahedra), as VTK XML UnstructuredGrid files: `<filename>_<step>.vtu` every
/// `exportEveryNumberOfSteps` steps, file 0 being the initial state, and the collection
/// `<filename>.pvd` listing them with their times, so that ParaView plays them as a series
/// (open the .pvd). Points only (no topology): one vertex cell per point.
/// Point data: velocity (m/s) for Vec3d states. DataArrays are ascii with 17 digits (exact for
/// doubles), or with `binary` inline base64, uncompressed, little-endian, UInt64 headers.
/// Coordinates as held by the state (SI: m).
class VTUExporter : public MeshExporter {
 public:
  VTUExporter();
  /// Writes the current state as file number `index` at `time` (s), and rewrites the .pvd;
  /// returns the .vtu path written, "" on failure.
  std::string write(int index, double time) override;
  /// State: MeshExporter's, and the series. Restoring rewrites the .pvd, if this instance wrote
  /// one, so that it lists the restored series.
  void saveState(StateArchive& out) const override;
  void restoreState(const StateArchive& in) override;

 protected:
  void clearWritten() override { series_.clear(); }

 private:
  bool writePvd();

  Data<bool> binary_;
  std::vector<std::pair<double, std::string>> series_;  // (time in s, .vtu file name)
  bool pvd_written_ = false;  // by this instance (not state: what is on its disk)
};

}  // namespace haystack::components
