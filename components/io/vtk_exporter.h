#pragma once

#include <string>

#include "framework/base_mechanical_state.h"
#include "framework/base_topology.h"
#include "framework/component.h"
#include "framework/data.h"
#include "framework/link.h"

namespace haystack::components {

/// Writes the node's mechanical object, with the cells of the node's topology, as legacy VTK
/// files (UNSTRUCTURED_GRID, ASCII) that ParaView reads: `<filename>_<step>.vtk`, every
/// `exportEveryNumberOfSteps` steps (SOFA's VTKExporter), file 0 being the initial state.
/// Point data: velocity.
class VTKExporter : public Component {
 public:
  VTKExporter();
  void init() override;
  void reset() override;
  void onBeginStep(double time, double dt) override;
  void onEndStep(double time, double dt) override;
  /// Writes the current state as file number `index`; returns the path written, "" on failure.
  std::string write(int index, double time);

 private:
  Data<std::string> filename_;
  Data<int> every_;
  Data<bool> edges_;
  Data<bool> triangles_;
  Data<bool> tetras_;
  Data<bool> export_at_begin_;
  Link<BaseMechanicalState> mstate_;
  Link<BaseTopology> topology_;
  int steps_ = 0;
  int written_ = 0;
};

}  // namespace haystack::components
