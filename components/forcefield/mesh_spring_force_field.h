#pragma once

#include "components/forcefield/spring_force_field.h"
#include "framework/base_topology.h"

namespace haystack::components {

/// Springs along the edges of a mesh (SOFA's MeshSpringForceField): the topology's edges, and the
/// edges of its triangles and tetrahedra, each edge once (the first kind listed wins), at its rest
/// length. Each kind may have its own stiffness and damping; by default `stiffness` and `damping`.
/// As in SOFA, these are per unit length: a spring of rest length l gets stiffness k/l (N/m) and
/// damping c/l (N·s/m), so that a mesh refined along an edge keeps the edge's stiffness (an edge
/// of zero length keeps k and c).
class MeshSpringForceField : public SpringForceField {
 public:
  MeshSpringForceField();

 protected:
  bool makeSprings(std::vector<Spring>& springs) override;

 private:
  Data<double> lines_stiffness_;
  Data<double> lines_damping_;
  Data<double> triangles_stiffness_;
  Data<double> triangles_damping_;
  Data<double> tetrahedra_stiffness_;
  Data<double> tetrahedra_damping_;
  Link<BaseTopology> topology_;
};

}  // namespace haystack::components
