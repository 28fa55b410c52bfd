#include "components/loader/mesh_gmsh_loader.h"
#include "components/loader/mesh_obj_loader.h"
#include "components/loader/mesh_stl_loader.h"
#include "components/loader/mesh_vtk_loader.h"
#include "components/register_components.h"

namespace haystack::components {

void registerLoaderComponents(Factory& factory) {
  factory.add<MeshGmshLoader>("MeshGmshLoader", "",
                              "reads a Gmsh mesh (.msh: MSH 4.1, 2.x and 1, ASCII)");
  factory.add<MeshVTKLoader>("MeshVTKLoader", "",
                             "reads a VTK mesh (legacy .vtk ASCII/binary, XML .vtu/.vtp)");
  factory.add<MeshOBJLoader>("MeshOBJLoader", "", "reads a Wavefront OBJ surface mesh (.obj)");
  factory.addAlias("MeshObjLoader", "MeshOBJLoader");  // SOFA's older name
  factory.add<MeshSTLLoader>("MeshSTLLoader", "", "reads an STL surface mesh (.stl)");
}

}  // namespace haystack::components
