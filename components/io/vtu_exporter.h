#pragma once

#include <string>
#include <utility>
#include <vector>

#include "framework/base_mechanical_state.h"
#include "framework/base_topology.h"
#include "framework/component.h"
#include "framework/data.h"
#include "framework/link.h"

namespace haystack::components {

/// Writes the node's mechanical object, with the cells of the node's topology (edges, triangles,
/// tetrahedra), as VTK XML UnstructuredGrid files: `<filename>_<step>.vtu` every
/// `exportEveryNumberOfSteps` steps, file 0 being the initial state, and the collection
/// `<filename>.pvd` listing them with their times, so that ParaView plays them as a series
/// (open the .pvd). Points only (no topology): one vertex cell per point.
/// Point data: velocity (m/s) for Vec3d states. DataArrays are ascii with 17 digits (exact for
/// doubles), or with `binary` inline base64, uncompressed, little-endian, UInt64 headers.
/// Coordinates as held by the state (SI: m).
class VTUExporter : public Component {
 public:
  VTUExporter();
  void init() override;
  void reset() override;
  void onBeginStep(double time, double dt) override;
  void onEndStep(double time, double dt) override;
  /// Writes the current state as file number `index` at `time` (s), and rewrites the .pvd;
  /// returns the .vtu path written, "" on failure.
  std::string write(int index, double time);

 private:
  bool writePvd();

  Data<std::string> filename_;
  Data<int> every_;
  Data<bool> edges_;
  Data<bool> triangles_;
  Data<bool> tetras_;
  Data<bool> export_at_begin_;
  Data<bool> binary_;
  Link<BaseMechanicalState> mstate_;
  Link<BaseTopology> topology_;
  int steps_ = 0;
  int written_ = 0;
  std::vector<std::pair<double, std::string>> series_;  // (time in s, .vtu file name)
};

}  // namespace haystack::components
