#include "components/mass/uniform_mass.h"

#include "framework/state_access.h"

namespace haystack::components {

template <class DataTypes>
UniformMass<DataTypes>::UniformMass()
    : vertex_mass_(this, "vertexMass", {1.0}, "kg",
                   "mass of each node; Rigid3d: also \"mass volume I11 I12 ... I33\", the 3x3 "
                   "inertia per unit mass in m^2 (body frame); alias 'mass' (SOFA's older name)",
                   check::nonNegativeNumbers),
      total_mass_(this, "totalMass", 1.0, "kg", "total mass, spread evenly over the nodes",
                  check::nonNegativeNumber),
      mstate_(this, "mstate", "MechanicalObject", "the state (default: the node's)") {
  this->addFieldAlias(&vertex_mass_, "mass");  // SOFA's older name of vertexMass
}

template <class DataTypes>
void UniformMass<DataTypes>::init() {
  auto* state = findState<DataTypes>(*this, mstate_);
  if (!state) return;
  const auto& vm = *vertex_mass_;
  const bool rigid = DataTypes::kDerivDim == 6;
  if (!(vm.size() == 1 || (rigid && vm.size() == 11))) {
    error(vertex_mass_, rigid ? "expected 1 number (mass) or 11 (mass volume 3x3 inertia), got " +
                                    std::to_string(vm.size())
                              : "expected 1 number, got " + std::to_string(vm.size()));
    return;
  }
  // SOFA's rule for Rigid3d: with both, totalMass gives the mass and vertexMass keeps giving the
  // inertia (per unit mass); so N frames share a total mass with a chosen inertia.
  const bool rigid_inertia_with_total = rigid && vm.size() == 11 && total_mass_.isSet();
  if (total_mass_.isSet() && vertex_mass_.isSet() && !rigid_inertia_with_total) {
    error(total_mass_, "give either totalMass or vertexMass, not both");
    return;
  }
  const Index n = state->size();
  if (rigid_inertia_with_total) {
    std::string first;
    detail::appendDouble(first, vm[0]);
    info(
        "totalMass gives each frame's mass; vertexMass gives the inertia per unit mass (its mass " +
        first + " is not used)");
  }
  if (total_mass_.isSet() || !vertex_mass_.isSet()) {
    // SOFA's default when neither is given: vertexMass 1.
    node_mass_ = total_mass_.isSet() ? (n > 0 ? *total_mass_ / n : 0.0) : vm[0];
  } else {
    node_mass_ = vm[0];
  }
  if (rigid && vm.size() == 11) {
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) unit_inertia_(i, j) = vm[2 + 3 * i + j];
  }
}

namespace {

// Rotational inertia of a frame in the world frame: R (m Î) Rᵀ.
Mat3 worldInertia(const Rigid3& frame, double mass, const Mat3& unit_inertia) {
  const Mat3 r = frame.orientation.toRotationMatrix();
  return r * (mass * unit_inertia) * r.transpose();
}

}  // namespace

template <class DataTypes>
void UniformMass<DataTypes>::addMDx(double factor) {
  auto* s = mstate_.get();
  const auto& dx = s->vec(DerivVec::kDx);
  auto& df = s->vec(DerivVec::kDf);
  if constexpr (DataTypes::kDerivDim == 3) {
    for (std::size_t i = 0; i < dx.size(); ++i) df[i] += (factor * node_mass_) * dx[i];
  } else {
    for (std::size_t i = 0; i < dx.size(); ++i) {
      df[i].template head<3>() += (factor * node_mass_) * dx[i].template head<3>();
      df[i].template tail<3>() +=
          factor * worldInertia(s->x()[i], node_mass_, unit_inertia_) * dx[i].template tail<3>();
    }
  }
}

template <class DataTypes>
void UniformMass<DataTypes>::addToMatrix(MatrixAccumulator& matrix, double factor) {
  auto* s = mstate_.get();
  const long base = matrix.offset(s);
  if (base < 0) return;
  constexpr int D = DataTypes::kDerivDim;
  for (Index i = 0; i < s->size(); ++i) {
    const Index r = static_cast<Index>(base) + i * D;
    for (int k = 0; k < 3; ++k) matrix.add(r + k, r + k, factor * node_mass_);
    if constexpr (D == 6)
      matrix.add(r + 3, r + 3, Mat3(factor * worldInertia(s->x()[i], node_mass_, unit_inertia_)));
  }
}

template <class DataTypes>
void UniformMass<DataTypes>::addGravityForce(const Vec3& gravity) {
  auto& f = mstate_->f();
  for (auto& fi : f) fi.template head<3>() += node_mass_ * gravity;
}

template <class DataTypes>
double UniformMass<DataTypes>::kineticEnergy() const {
  const auto* s = mstate_.get();
  double e = 0;
  for (Index i = 0; i < s->size(); ++i) {
    const auto& v = s->v()[i];
    e += node_mass_ * v.template head<3>().squaredNorm();
    if constexpr (DataTypes::kDerivDim == 6) {
      const Vec3 w = v.template tail<3>();
      e += w.dot(worldInertia(s->x()[i], node_mass_, unit_inertia_) * w);
    }
  }
  return 0.5 * e;
}

template <class DataTypes>
double UniformMass<DataTypes>::totalMass() const {
  return node_mass_ * (mstate_ ? mstate_->size() : 0);
}

template class UniformMass<Vec3Types>;
template class UniformMass<Rigid3Types>;

}  // namespace haystack::components
