#include "components/topology/tetrahedron_set_topology_container.h"

namespace haystack::components {

TetrahedronSetTopologyContainer::TetrahedronSetTopologyContainer() {
  addFieldAlias(&tetrahedra_, "tetras");
  setFields({&position_, &nb_points_, &edges_, &triangles_, nullptr, &tetrahedra_});
}

}  // namespace haystack::components
