#pragma once

#include <vector>

#include "components/topology/topology_container.h"

namespace haystack::components {

/// SOFA's MeshTopology: a fixed mesh of points, edges, triangles, quads and tetrahedra, usually
/// taken from a loader with `src="@loader"`. As in SOFA: when no edges are given they are derived
/// from the tetrahedra if any, else from the triangles and quads; when no triangles are given and
/// there are tetrahedra, `triangles` becomes every face of the tetrahedra.
class MeshTopology : public TopologyContainer {
 public:
  MeshTopology();

 protected:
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
};

}  // namespace haystack::components
