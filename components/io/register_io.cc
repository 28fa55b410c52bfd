#include "components/io/vtk_exporter.h"
#include "components/io/write_state.h"
#include "components/register_components.h"

namespace haystack::components {

void registerIoComponents(Factory& factory) {
  factory.add<WriteState>("WriteState", "", "writes states in SOFA's text format");
  factory.add<VTKExporter>("VTKExporter", "", "writes meshes and states as legacy VTK files");
}

}  // namespace haystack::components
