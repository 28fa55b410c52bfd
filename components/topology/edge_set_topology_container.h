#pragma once

#include <vector>

#include "components/topology/topology_container.h"

namespace haystack::components {

/// SOFA's EdgeSetTopologyContainer: a set of edges (a wire, a beam's segments) over points.
class EdgeSetTopologyContainer : public TopologyContainer {
 public:
  EdgeSetTopologyContainer();

 protected:
  Data<std::vector<Vec3>> position_{
      this, "position", {}, "m", "point positions (n x 3), optional; alias 'points'"};
  Data<Index> nb_points_{this, "nbPoints", 0, "",
                         "number of points when no positions are given; 0: largest index + 1"};
  Data<bool> check_topology_{this, "checkTopology", false, "",
                             "SOFA's switch for extra checks (accepted; the checks always run)"};
  Data<std::vector<Edge>> edges_{this, "edges", {}, "", "edges, point index pairs (n_e x 2)"};
};

}  // namespace haystack::components
