#pragma once

#include <vector>

#include "components/topology/triangle_set_topology_container.h"

namespace haystack::components {

/// SOFA's TetrahedronSetTopologyContainer: a tetrahedral volume. As in SOFA, when no triangles are
/// given, `triangles` becomes every face of the tetrahedra, and when no edges are given, `edges`
/// every edge of the tetrahedra. boundaryTriangles() gives the outward boundary surface.
class TetrahedronSetTopologyContainer : public TriangleSetTopologyContainer {
 public:
  TetrahedronSetTopologyContainer();

 protected:
  Data<std::vector<Tetrahedron>> tetrahedra_{
      this, "tetrahedra", {}, "", "tetrahedra, point index quadruples (n_tet x 4); alias 'tetras'"};
  Data<bool> create_triangle_array_{
      this, "createTriangleArray", false, "",
      "SOFA's switch to build the faces (accepted; faces are always built when not given)"};
};

}  // namespace haystack::components
