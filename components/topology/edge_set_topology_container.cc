#include "components/topology/edge_set_topology_container.h"

namespace haystack::components {

EdgeSetTopologyContainer::EdgeSetTopologyContainer() {
  addFieldAlias(&position_, "points");
  setFields({&position_, &nb_points_, &edges_});
}

}  // namespace haystack::components
