#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "components/io/vtu_file.h"
#include "framework/base_mechanical_state.h"
#include "framework/base_topology.h"
#include "framework/component.h"
#include "framework/data.h"
#include "framework/link.h"

namespace haystack::components {

/// What the VTK exporters (VTKExporter, VTUExporter) share: the node's mechanical object, with
/// the cells of the node's topology, written as file number k every `exportEveryNumberOfSteps`
/// steps, file 0 being the initial state (`exportAtBegin`), SOFA's attributes.
///
/// State: the steps counted and the files written (their numbers). Restoring a state touches no
/// .vtk/.vtu file: the restored run writes its files under the same numbers as the run that
/// saved it, so the files it rewrites are what that run wrote; those numbered after where it
/// stops stay on disk from the longer run (a .pvd lists only the restored run's, see
/// VTUExporter).
class MeshExporter : public Component {
 public:
  /// The cells to write (3 line, 5 triangle, 10 tetrahedron; 1 vertex, one per point, when there
  /// is no cell to write, so that ParaView shows the points).
  using Cells = VtkCells;

  void init() override;
  void saveState(StateArchive& out) const override;
  void restoreState(const StateArchive& in) override;
  void onBeginStep(double time, double dt) override;
  void onEndStep(double time, double dt) override;
  /// Writes the current state as file number `index` at `time` (s); returns the path written,
  /// "" on failure (reported).
  virtual std::string write(int index, double time) = 0;

 protected:
  /// filename_help: what the files written are called.
  explicit MeshExporter(const std::string& filename_help);
  /// Clears what a derived exporter keeps of the files written (init()).
  virtual void clearWritten() {}
  /// The edges, triangles and tetrahedra asked for, for `points` points.
  Cells cells(std::size_t points) const;

  Data<std::string> filename_;
  Link<BaseMechanicalState> mstate_;

 private:
  Data<int> every_;
  Data<bool> edges_;
  Data<bool> triangles_;
  Data<bool> tetras_;
  Data<bool> export_at_begin_;
  Link<BaseTopology> topology_;
  int steps_ = 0;
  int written_ = 0;
};

}  // namespace haystack::components
