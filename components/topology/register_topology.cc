#include "components/register_components.h"
#include "components/topology/edge_set_topology_container.h"
#include "components/topology/mesh_topology.h"
#include "components/topology/quad_set_topology_container.h"
#include "components/topology/tetrahedron_set_topology_container.h"
#include "components/topology/triangle_set_topology_container.h"

namespace haystack::components {

void registerTopologyComponents(Factory& factory) {
  factory.add<MeshTopology>("MeshTopology", "",
                            "fixed mesh: points, edges, triangles, quads, tetrahedra");
  factory.add<EdgeSetTopologyContainer>("EdgeSetTopologyContainer", "", "a set of edges");
  factory.add<TriangleSetTopologyContainer>("TriangleSetTopologyContainer", "",
                                            "a triangulated surface; edges derived");
  factory.add<QuadSetTopologyContainer>("QuadSetTopologyContainer", "",
                                        "a surface of quadrangles; edges derived");
  factory.add<TetrahedronSetTopologyContainer>(
      "TetrahedronSetTopologyContainer", "",
      "a tetrahedral volume; faces, edges and the outward boundary derived");
}

}  // namespace haystack::components
