#include "components/topology/mesh_topology.h"

namespace haystack::components {

MeshTopology::MeshTopology() {
  addFieldAlias(&position_, "points");
  addFieldAlias(&edges_, "lines");
  addFieldAlias(&tetrahedra_, "tetras");
  setFields({&position_, nullptr, &edges_, &triangles_, &quads_, &tetrahedra_});
}

}  // namespace haystack::components
