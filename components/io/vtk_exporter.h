#pragma once

#include <string>

#include "components/io/mesh_exporter.h"

namespace haystack::components {

/// Writes the node's mechanical object, with the cells of the node's topology, as legacy VTK
/// files (UNSTRUCTURED_GRID, ASCII) that ParaView reads: `<filename>_<step>.vtk`, every
/// `exportEveryNumberOfSteps` steps (SOFA's VTKExporter), file 0 being the initial state.
/// Point data: velocity.
class VTKExporter : public MeshExporter {
 public:
  VTKExporter();
  std::string write(int index, double time) override;
};

}  // namespace haystack::components
