#pragma once

#include "components/forcefield/spring_force_field.h"
#include "framework/base_topology.h"

namespace haystack::components {

/// Springs along the edges of a mesh (SOFA's MeshSpringForceField): the topology's edges, and the
/// edges of its triangles and tetrahedra, each edge once, at its rest length. Each kind may have
/// its own stiffness and damping; by default `stiffness` and `damping`.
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
