#include "components/forcefield/mesh_spring_force_field.h"

#include <limits>
#include <map>

#include "framework/node.h"
#include "framework/state_access.h"

namespace haystack::components {

MeshSpringForceField::MeshSpringForceField()
    : SpringForceField(Meaning{"N", "stiffness per unit length of every edge's spring", "N.s",
                               "damping per unit length of every edge's spring"}),
      lines_stiffness_(this, "linesStiffness", 0.0, "N",
                       "stiffness of edge springs, per unit length", check::nonNegativeNumber),
      lines_damping_(this, "linesDamping", 0.0, "N.s", "damping of edge springs, per unit length",
                     check::nonNegativeNumber),
      triangles_stiffness_(this, "trianglesStiffness", 0.0, "N",
                           "stiffness of springs on triangle edges, per unit length",
                           check::nonNegativeNumber),
      triangles_damping_(this, "trianglesDamping", 0.0, "N.s",
                         "damping of springs on triangle edges, per unit length",
                         check::nonNegativeNumber),
      tetrahedra_stiffness_(this, "tetrahedraStiffness", 0.0, "N",
                            "stiffness of springs on tetrahedron edges, per unit length; alias "
                            "tetrasStiffness",
                            check::nonNegativeNumber),
      tetrahedra_damping_(this, "tetrahedraDamping", 0.0, "N.s",
                          "damping of springs on tetrahedron edges, per unit length; alias "
                          "tetrasDamping",
                          check::nonNegativeNumber),
      topology_(this, "topology", "topology container", "the mesh (default: the node's)") {
  // SOFA's older names.
  addFieldAlias(&tetrahedra_stiffness_, "tetrasStiffness");
  addFieldAlias(&tetrahedra_damping_, "tetrasDamping");
}

bool MeshSpringForceField::makeSprings(std::vector<Spring>& springs) {
  if (hasExplicitSprings()) {
    error(
        "MeshSpringForceField makes its springs from the topology: remove spring, indices1, "
        "indices2 and lengths");
    return false;
  }
  if (stiffness_->size() != 1 || damping_->size() != 1) {
    error("stiffness and damping take one value each here");
    return false;
  }
  if (!findTopology(*this, topology_)) {
    error("no topology in this node or above to take the edges from");
    return false;
  }
  const double ks = stiffness_->front();
  const double kd = damping_->front();
  auto value = [](const Data<double>& d, double fallback) { return d.isSet() ? *d : fallback; };
  std::map<std::pair<Index, Index>, std::pair<double, double>> edges;
  auto add = [&](Index a, Index b, double k, double c) {
    if (a > b) std::swap(a, b);
    edges.emplace(std::make_pair(a, b), std::make_pair(k, c));  // first kind listed wins
  };
  for (const auto& e : topology_->edges())
    add(e[0], e[1], value(lines_stiffness_, ks), value(lines_damping_, kd));
  for (const auto& t : topology_->triangles())
    for (int i = 0; i < 3; ++i)
      add(t[i], t[(i + 1) % 3], value(triangles_stiffness_, ks), value(triangles_damping_, kd));
  for (const auto& t : topology_->tetrahedra())
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j)
        add(t[i], t[j], value(tetrahedra_stiffness_, ks), value(tetrahedra_damping_, kd));
  const auto& x0 = first()->x0();
  for (const auto& [ab, kc] : edges) {
    if (ab.second >= x0.size()) {
      error("the topology " + topology_->path() + " refers to node " + std::to_string(ab.second) +
            " but the state has " + std::to_string(x0.size()) + " nodes");
      return false;
    }
    // Per unit length, as SOFA's MeshSpringForceField::addSpring divides them.
    const double length = (x0[ab.second] - x0[ab.first]).norm();
    const double per = length > std::numeric_limits<double>::epsilon() ? 1.0 / length : 1.0;
    springs.push_back({ab.first, ab.second, kc.first * per, kc.second * per, length});
  }
  if (springs.empty()) {
    error("the topology " + topology_->path() + " has no edges");
    return false;
  }
  return true;
}

}  // namespace haystack::components
