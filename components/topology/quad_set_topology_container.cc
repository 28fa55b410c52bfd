#include "components/topology/quad_set_topology_container.h"

namespace haystack::components {

QuadSetTopologyContainer::QuadSetTopologyContainer() {
  setFields({&position_, &nb_points_, &edges_, nullptr, &quads_});
}

}  // namespace haystack::components
