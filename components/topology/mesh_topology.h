#pragma once

#include <string>
#include <vector>

#include "components/topology/topology_container.h"

namespace haystack::components {

/// SOFA's MeshTopology: a fixed mesh of points, edges, triangles, quads, tetrahedra and
/// hexahedra, usually taken from a loader with `src="@loader"`, or read from `filename` itself
/// (.obj, .msh, .vtk/.vtu/.vtp, .stl, as the loaders read them, untransformed). As in SOFA: when
/// no edges are given they are derived from the tetrahedra if any, else from the triangles and
/// quads; when no triangles are given and there are tetrahedra, `triangles` becomes every face
/// of the tetrahedra; when no quads are given and there are hexahedra, every face of the
/// hexahedra. Nothing here simulates hexahedra: they are topology for other components.
class MeshTopology : public TopologyContainer {
 public:
  MeshTopology();
  void init() override;

 protected:
  Data<std::string> filename_{this, "filename", "", "",
                              "mesh file to read the points and elements from (instead of giving "
                              "them); relative to the scene file's folder"};
  Data<std::vector<Vec3>> position_{
      this, "position", {}, "m", "point positions (n x 3), optional; alias 'points'"};
  Data<std::vector<Edge>> edges_{
      this, "edges", {}, "", "edges, point index pairs (n_e x 2); alias 'lines'"};
  Data<std::vector<Triangle>> triangles_{
      this, "triangles", {}, "", "triangles, point index triples (n_t x 3)"};
  Data<std::vector<Quad>> quads_{
      this, "quads", {}, "", "quadrangles, point index quadruples (n_q x 4)"};
  Data<std::vector<Tetrahedron>> tetrahedra_{
      this, "tetrahedra", {}, "", "tetrahedra, point index quadruples (n_tet x 4); alias 'tetras'"};
  Data<std::vector<Hexahedron>> hexahedra_{
      this,
      "hexahedra",
      {},
      "",
      "hexahedra, point index octuples (n_hex x 8, VTK's order); alias 'hexas'"};

 private:
  /// Reads `filename` into the fields; false after reporting on it.
  bool readFile();
  std::string read_file_;  // the file whose content the fields hold, "" if none
};

}  // namespace haystack::components
