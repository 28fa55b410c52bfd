#pragma once

#include <vector>

#include "components/topology/edge_set_topology_container.h"

namespace haystack::components {

/// SOFA's TriangleSetTopologyContainer: a triangulated surface. When no edges are given they are
/// derived from the triangles (SOFA's order: edge j of triangle t is (t[j+1], t[j+2])).
class TriangleSetTopologyContainer : public EdgeSetTopologyContainer {
 public:
  TriangleSetTopologyContainer();

 protected:
  Data<std::vector<Triangle>> triangles_{
      this, "triangles", {}, "", "triangles, point index triples (n_t x 3)"};
};

}  // namespace haystack::components
