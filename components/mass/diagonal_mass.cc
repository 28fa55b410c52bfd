#include "components/mass/diagonal_mass.h"

#include "framework/node.h"
#include "framework/state_access.h"

namespace haystack::components {

DiagonalMass::DiagonalMass()
    : mass_density_(this, "massDensity", 1.0, "kg/m^3",
                    "density (kg/m³ on tetrahedra, kg/m² on triangles, kg/m on edges)",
                    check::positiveNumber),
      total_mass_(this, "totalMass", 1.0, "kg", "total mass, lumped to the nodes",
                  check::positiveNumber),
      vertex_mass_(this, "vertexMass", {}, "kg", "mass of each node (n)",
                   check::nonNegativeNumbers),
      mstate_(this, "mstate", "MechanicalObject<Vec3d>", "the state (default: the node's)"),
      topology_(this, "topology", "topology container", "the mesh (default: the node's)") {}

void DiagonalMass::init() {
  auto* state = findState<Vec3Types>(*this, mstate_);
  if (!state) return;
  const int given = mass_density_.isSet() + total_mass_.isSet() + vertex_mass_.isSet();
  if (given > 1) {
    error("give only one of massDensity, totalMass and vertexMass");
    return;
  }
  const Index n = state->size();
  if (vertex_mass_.isSet()) {
    if (vertex_mass_->size() != n) {
      error(vertex_mass_, "expected " + std::to_string(n) + " values (one per node), got " +
                              std::to_string(vertex_mass_->size()));
      return;
    }
    node_masses_ = *vertex_mass_;
    return;
  }
  if (!findTopology(*this, topology_)) {
    error("no topology in this node or above to lump the mass over (or give vertexMass)");
    return;
  }
  const auto& x = state->x0();
  std::vector<double> measure(n, 0.0);  // lumped volume, area or length per node
  auto check_index = [&](Index i) {
    if (i >= n) {
      error("the topology " + topology_->path() + " refers to node " + std::to_string(i) +
            " but the state has " + std::to_string(n) + " nodes");
      return false;
    }
    return true;
  };
  if (!topology_->tetrahedra().empty()) {
    for (const auto& t : topology_->tetrahedra()) {
      for (Index i : t)
        if (!check_index(i)) return;
      const double v =
          std::abs((x[t[1]] - x[t[0]]).dot((x[t[2]] - x[t[0]]).cross(x[t[3]] - x[t[0]]))) / 6.0;
      for (Index i : t) measure[i] += v / 4.0;
    }
  } else if (!topology_->triangles().empty()) {
    for (const auto& t : topology_->triangles()) {
      for (Index i : t)
        if (!check_index(i)) return;
      const double a = 0.5 * (x[t[1]] - x[t[0]]).cross(x[t[2]] - x[t[0]]).norm();
      for (Index i : t) measure[i] += a / 3.0;
    }
  } else if (!topology_->edges().empty()) {
    for (const auto& e : topology_->edges()) {
      for (Index i : e)
        if (!check_index(i)) return;
      const double l = (x[e[1]] - x[e[0]]).norm();
      for (Index i : e) measure[i] += l / 2.0;
    }
  } else {
    error("the topology " + topology_->path() + " has no edges, triangles or tetrahedra");
    return;
  }
  double total_measure = 0;
  for (double m : measure) total_measure += m;
  if (!(total_measure > 0)) {
    error("the mesh has zero total size: cannot lump a mass over it");
    return;
  }
  const double density = total_mass_.isSet() ? *total_mass_ / total_measure : *mass_density_;
  node_masses_.resize(n);
  for (Index i = 0; i < n; ++i) node_masses_[i] = density * measure[i];
}

void DiagonalMass::addMDx(double factor) {
  const auto& dx = mstate_->vec(DerivVec::kDx);
  auto& df = mstate_->vec(DerivVec::kDf);
  for (std::size_t i = 0; i < dx.size(); ++i) df[i] += (factor * node_masses_[i]) * dx[i];
}

void DiagonalMass::addToMatrix(MatrixAccumulator& matrix, double factor) {
  const long base = matrix.offset(mstate_.get());
  if (base < 0) return;
  for (Index i = 0; i < node_masses_.size(); ++i)
    for (int k = 0; k < 3; ++k)
      matrix.add(static_cast<Index>(base) + 3 * i + k, static_cast<Index>(base) + 3 * i + k,
                 factor * node_masses_[i]);
}

void DiagonalMass::addGravityForce(const Vec3& gravity) {
  auto& f = mstate_->f();
  for (std::size_t i = 0; i < f.size(); ++i) f[i] += node_masses_[i] * gravity;
}

double DiagonalMass::kineticEnergy() const {
  double e = 0;
  const auto& v = mstate_->v();
  for (std::size_t i = 0; i < v.size(); ++i) e += node_masses_[i] * v[i].squaredNorm();
  return 0.5 * e;
}

double DiagonalMass::totalMass() const {
  double m = 0;
  for (double mi : node_masses_) m += mi;
  return m;
}

}  // namespace haystack::components
