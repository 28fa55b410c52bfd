#pragma once

#include <vector>

#include "components/topology/edge_set_topology_container.h"

namespace haystack::components {

/// SOFA's QuadSetTopologyContainer: a surface of quadrangles. When no edges are given they are
/// derived from the quads.
class QuadSetTopologyContainer : public EdgeSetTopologyContainer {
 public:
  QuadSetTopologyContainer();

 protected:
  Data<std::vector<Quad>> quads_{
      this, "quads", {}, "", "quadrangles, point index quadruples (n_q x 4)"};
};

}  // namespace haystack::components
