#include "components/io/vtk_exporter.h"
#include "components/io/vtu_exporter.h"
#include "components/io/write_state.h"
#include "components/register_components.h"

namespace haystack::components {

void registerIoComponents(Factory& factory) {
  factory.add<WriteState>("WriteState", "", "writes states in SOFA's text format");
  factory.add<VTKExporter>("VTKExporter", "", "writes meshes and states as legacy VTK files");
  factory.add<VTUExporter>("VTUExporter", "",
                           "writes meshes and states as VTK XML .vtu files and a .pvd series");
}

}  // namespace haystack::components
