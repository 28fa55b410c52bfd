#include "components/topology/triangle_set_topology_container.h"

namespace haystack::components {

TriangleSetTopologyContainer::TriangleSetTopologyContainer() {
  setFields({&position_, &nb_points_, &edges_, &triangles_});
}

}  // namespace haystack::components
