#include "components/state/mechanical_object.h"

#include <sstream>
#include <type_traits>

#include "framework/base_topology.h"
#include "framework/node.h"

namespace haystack::components {

Quat rotationFromEulerDegrees(const Vec3& degrees) {
  const Vec3 r = degrees * (EIGEN_PI / 180.0);
  return Quat(Eigen::AngleAxisd(r.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(r.y(), Vec3::UnitY()) *
              Eigen::AngleAxisd(r.x(), Vec3::UnitX()));
}

namespace {

void transform(Vec3& p, const Vec3& scale, const Quat& rotation, const Vec3& translation) {
  p = rotation * p.cwiseProduct(scale) + translation;
}
void transform(Rigid3& p, const Vec3& scale, const Quat& rotation, const Vec3& translation) {
  p.center = rotation * p.center.cwiseProduct(scale) + translation;
  p.orientation = (rotation * p.orientation).normalized();
}

// SOFA's text form of state vectors, as WriteState writes them (6 significant digits).
void write(std::ostream& out, const Vec3& v) { out << v[0] << ' ' << v[1] << ' ' << v[2]; }
void write(std::ostream& out, const Vec6& v) {
  for (int i = 0; i < 6; ++i) out << (i ? " " : "") << v[i];
}
void write(std::ostream& out, const Rigid3& r) {
  write(out, r.center);
  const auto& q = r.orientation;
  out << ' ' << q.x() << ' ' << q.y() << ' ' << q.z() << ' ' << q.w();
}

template <class T>
std::string writeAll(const std::vector<T>& values, int digits) {
  std::ostringstream out;
  out.precision(digits);
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) out << ' ';
    write(out, values[i]);
  }
  return out.str();
}

template <class Coord>
Coord zeroCoord() {
  if constexpr (std::is_same_v<Coord, Vec3>) {
    return Vec3::Zero();
  } else {
    return Coord{};
  }
}

template <class Coord>
std::vector<Coord> fromPoints(const std::vector<Vec3>& points);
template <>
std::vector<Vec3> fromPoints<Vec3>(const std::vector<Vec3>& points) {
  return points;
}
template <>
std::vector<Rigid3> fromPoints<Rigid3>(const std::vector<Vec3>& points) {
  std::vector<Rigid3> out(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) out[i].center = points[i];
  return out;
}

}  // namespace

template <class DataTypes>
MechanicalObject<DataTypes>::MechanicalObject()
    : position_(this, "position", {}, "m", "initial positions (n), world frame"),
      velocity_(this, "velocity", {}, "m/s", "initial velocities (n, or empty for zero)"),
      rest_position_(this, "rest_position", {}, "m",
                     "rest positions (n, or empty for the initial positions)"),
      external_force_(this, "externalForce", {}, "N",
                      "SOFA's external forces; accepted only when empty"),
      translation_(this, "translation", Vec3::Zero(), "m", "translation applied at init"),
      rotation_(this, "rotation", Vec3::Zero(), "deg",
                "rotation applied at init: Euler angles about x, y, z"),
      scale_(this, "scale3d", Vec3::Ones(), "1", "scale applied at init, per axis"),
      size_(this, "size", 0, "1", "number of nodes when no position is given (at the origin)") {
  this->addFieldAlias(&rest_position_, "restPosition");
}

template <class DataTypes>
void MechanicalObject<DataTypes>::init() {
  std::vector<Coord> x = *position_;
  if (x.empty()) {
    if (size_.isSet()) {
      x.assign(*size_, zeroCoord<Coord>());
    } else if (auto* topology = this->node()->template get<BaseTopology>()) {
      x = fromPoints<Coord>(topology->positions());
    }
  } else if (size_.isSet() && *size_ != x.size()) {
    this->error(size_, "size " + std::to_string(*size_) + " does not match the " +
                           std::to_string(x.size()) + " positions given");
  }
  const Index n = static_cast<Index>(x.size());
  if (!velocity_->empty() && velocity_->size() != n) {
    this->error(velocity_, "expected " + std::to_string(n) +
                               " velocities (one per position), got " +
                               std::to_string(velocity_->size()));
  }
  if (!rest_position_->empty() && rest_position_->size() != n) {
    this->error(rest_position_, "expected " + std::to_string(n) +
                                    " rest positions (one per position), got " +
                                    std::to_string(rest_position_->size()));
  }
  if (!external_force_->empty()) {
    this->error(external_force_, "not supported: use a ConstantForceField");
  }
  if (this->errorCount() > 0) return;

  std::vector<Coord> rest = rest_position_->empty() ? x : *rest_position_;
  const Quat rotation = rotationFromEulerDegrees(*rotation_);
  if (*scale_ != Vec3::Ones() || *rotation_ != Vec3::Zero() || *translation_ != Vec3::Zero()) {
    for (auto& p : x) transform(p, *scale_, rotation, *translation_);
    for (auto& p : rest) transform(p, *scale_, rotation, *translation_);
  }
  initial_x_ = x;
  x0_ = rest;
  x_ = initial_x_;
  for (auto& v : vecs_) v.assign(n, Deriv::Zero());
  if (!velocity_->empty()) vecs_[static_cast<int>(DerivVec::kVelocity)] = *velocity_;
}

template <class DataTypes>
void MechanicalObject<DataTypes>::saveState(StateArchive& out) const {
  out.save(x_);
  out.save(x0_);
  for (const auto& v : vecs_) out.save(v);
}

template <class DataTypes>
void MechanicalObject<DataTypes>::restoreState(const StateArchive& in) {
  in.restore(x_);
  HAYSTACK_ASSERT(x_.size() == initial_x_.size(),
                  "restoring " + std::to_string(x_.size()) + " positions into " + this->path() +
                      ", which has " + std::to_string(initial_x_.size()) +
                      " (a state of another scene)");
  in.restore(x0_);
  for (auto& v : vecs_) in.restore(v);
}

template <class DataTypes>
Eigen::Map<Eigen::VectorXd> MechanicalObject<DataTypes>::deriv(DerivVec id) {
  auto& v = vecs_[static_cast<int>(id)];
  return Eigen::Map<Eigen::VectorXd>(v.empty() ? nullptr : v[0].data(),
                                     static_cast<Eigen::Index>(v.size()) * DataTypes::kDerivDim);
}

template <class DataTypes>
Eigen::Map<const Eigen::VectorXd> MechanicalObject<DataTypes>::deriv(DerivVec id) const {
  const auto& v = vecs_[static_cast<int>(id)];
  return Eigen::Map<const Eigen::VectorXd>(
      v.empty() ? nullptr : v[0].data(),
      static_cast<Eigen::Index>(v.size()) * DataTypes::kDerivDim);
}

template <class DataTypes>
void MechanicalObject<DataTypes>::addToPosition(const Eigen::Ref<const Eigen::VectorXd>& dx,
                                                double factor) {
  constexpr int D = DataTypes::kDerivDim;
  for (std::size_t i = 0; i < x_.size(); ++i) {
    const Deriv d = dx.template segment<D>(static_cast<Eigen::Index>(i) * D);
    DataTypes::addTo(x_[i], d, factor);
  }
}

template <class DataTypes>
std::vector<Vec3> MechanicalObject<DataTypes>::points() const {
  std::vector<Vec3> out(x_.size());
  for (std::size_t i = 0; i < x_.size(); ++i) out[i] = DataTypes::point(x_[i]);
  return out;
}

template <class DataTypes>
std::string MechanicalObject<DataTypes>::printPosition(int digits) const {
  return writeAll(x_, digits);
}

template <class DataTypes>
std::string MechanicalObject<DataTypes>::printVelocity(int digits) const {
  return writeAll(vecs_[static_cast<int>(DerivVec::kVelocity)], digits);
}

template <class DataTypes>
std::string MechanicalObject<DataTypes>::printRestPosition(int digits) const {
  return writeAll(x0_, digits);
}

template class MechanicalObject<Vec3Types>;
template class MechanicalObject<Rigid3Types>;

}  // namespace haystack::components
