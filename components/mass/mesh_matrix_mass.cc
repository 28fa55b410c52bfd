#include "components/mass/mesh_matrix_mass.h"

#include "framework/node.h"
#include "framework/state_access.h"

namespace haystack::components {

MeshMatrixMass::MeshMatrixMass()
    : mass_density_(this, "massDensity", 1000.0, "kg/m^3",
                    "density of the material; when not given, the total mass is totalMass (as "
                    "SOFA: 1 kg by default)",
                    check::positiveNumber),
      total_mass_(this, "totalMass", 1.0, "kg", "total mass, used unless massDensity is given",
                  check::positiveNumber),
      lumping_(this, "lumping", false, "", "lump the mass matrix to its diagonal"),
      mstate_(this, "mstate", "MechanicalObject<Vec3d>", "the state (default: the node's)"),
      topology_(this, "topology", "topology container with tetrahedra",
                "the mesh (default: the node's)") {}

void MeshMatrixMass::init() {
  node_masses_.clear();
  element_masses_.clear();
  total_ = 0;
  auto* state = findState<Vec3Types>(*this, mstate_);
  if (!state) return;
  if (mass_density_.isSet() && total_mass_.isSet()) {
    error("give either massDensity or totalMass, not both");
    return;
  }
  if (!findTopology(*this, topology_) || topology_->tetrahedra().empty()) {
    error("no topology with tetrahedra in this node or above");
    return;
  }
  const auto& x0 = state->x0();
  const auto& tets = topology_->tetrahedra();
  double volume = 0;
  std::vector<double> volumes(tets.size());
  for (std::size_t t = 0; t < tets.size(); ++t) {
    for (Index i : tets[t])
      if (i >= x0.size()) {
        error("tetrahedron " + std::to_string(t) + " refers to node " + std::to_string(i) +
              " but the state has " + std::to_string(x0.size()) + " nodes");
        return;
      }
    const auto& k = tets[t];
    volumes[t] =
        std::abs((x0[k[1]] - x0[k[0]]).dot((x0[k[2]] - x0[k[0]]).cross(x0[k[3]] - x0[k[0]]))) / 6.0;
    volume += volumes[t];
  }
  // SOFA's rule: the density when given, else the total mass (its default included).
  const double density = mass_density_.isSet() ? *mass_density_ : *total_mass_ / volume;
  element_masses_.resize(tets.size());
  node_masses_.assign(x0.size(), 0.0);
  for (std::size_t t = 0; t < tets.size(); ++t) {
    element_masses_[t] = density * volumes[t];
    for (Index i : tets[t]) node_masses_[i] += element_masses_[t] / 4;
    total_ += element_masses_[t];
  }
}

void MeshMatrixMass::addMDx(double factor) {
  const auto& dx = mstate_->vec(DerivVec::kDx);
  auto& df = mstate_->vec(DerivVec::kDf);
  if (*lumping_) {
    for (std::size_t i = 0; i < dx.size(); ++i) df[i] += (factor * node_masses_[i]) * dx[i];
    return;
  }
  const auto& tets = topology_->tetrahedra();
  for (std::size_t t = 0; t < tets.size(); ++t) {
    const auto& k = tets[t];
    const Vec3 sum = dx[k[0]] + dx[k[1]] + dx[k[2]] + dx[k[3]];
    const double m = factor * element_masses_[t] / 20.0;
    // (M dx)_i = m (sum_j dx_j + dx_i)
    for (Index i : k) df[i] += m * (sum + dx[i]);
  }
}

void MeshMatrixMass::addToMatrix(MatrixAccumulator& matrix, double factor) {
  const long base = matrix.offset(mstate_.get());
  if (base < 0) return;
  const Index b = static_cast<Index>(base);
  if (*lumping_) {
    for (Index i = 0; i < node_masses_.size(); ++i)
      for (int c = 0; c < 3; ++c)
        matrix.add(b + 3 * i + c, b + 3 * i + c, factor * node_masses_[i]);
    return;
  }
  const auto& tets = topology_->tetrahedra();
  for (std::size_t t = 0; t < tets.size(); ++t) {
    const double m = factor * element_masses_[t] / 20.0;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        matrix.add(b + 3 * tets[t][i], b + 3 * tets[t][j],
                   Mat3((i == j ? 2 * m : m) * Mat3::Identity()));
  }
}

void MeshMatrixMass::addGravityForce(const Vec3& gravity) {
  // Row sums of the consistent matrix equal the lumped masses: the same weight either way.
  auto& f = mstate_->f();
  for (std::size_t i = 0; i < f.size(); ++i) f[i] += node_masses_[i] * gravity;
}

double MeshMatrixMass::kineticEnergy() const {
  const auto& v = mstate_->v();
  double e = 0;
  if (*lumping_) {
    for (std::size_t i = 0; i < v.size(); ++i) e += node_masses_[i] * v[i].squaredNorm();
    return 0.5 * e;
  }
  const auto& tets = topology_->tetrahedra();
  for (std::size_t t = 0; t < tets.size(); ++t) {
    const auto& k = tets[t];
    const Vec3 sum = v[k[0]] + v[k[1]] + v[k[2]] + v[k[3]];
    e += element_masses_[t] / 20.0 *
         (sum.squaredNorm() + v[k[0]].squaredNorm() + v[k[1]].squaredNorm() +
          v[k[2]].squaredNorm() + v[k[3]].squaredNorm());
  }
  return 0.5 * e;
}

}  // namespace haystack::components
