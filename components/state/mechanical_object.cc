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
      velocity_(this, "velocity", {}, "m/s",
                "initial velocities (n, or empty for zero; zeros of any count too, as SOFA's "
                "saved scenes write them)"),
      rest_position_(this, "rest_position", {}, "m",
                     "rest positions (n, or empty for the initial positions)"),
      external_force_(this, "externalForce", {}, "N",
                      "SOFA's external forces; accepted only when empty or zero"),
      translation_(this, "translation", Vec3::Zero(), "m", "translation applied at init"),
      rotation_(this, "rotation", Vec3::Zero(), "deg",
                "rotation applied at init: Euler angles about x, y, z"),
      scale_(this, "scale3d", Vec3::Ones(), "1", "scale applied at init, per axis"),
      size_(this, "size", 0, "1", "number of nodes when no position is given (at the origin)"),
      rest_scale_(this, "restScale", 1.0, "1",
                  "rest positions, when not given, are the initial ones times this (SOFA's "
                  "pre-tension)",
                  check::positiveNumber),
      translation2_(this, "translation2", Vec3::Zero(), "m",
                    "translation applied after the rest positions were taken"),
      rotation2_(this, "rotation2", Vec3::Zero(), "deg",
                 "rotation applied after the rest positions were taken (Euler angles)"),
      use_topology_(this, "useTopology", true, "",
                    "take the positions from the node's topology when none are given"),
      uniform_scale_(this, "scale", 1.0, "1", "SOFA's uniform scale: scale3d = (s, s, s)"),
      sx_(this, "sx", 1.0, "1", "SOFA's scale3d x"),
      sy_(this, "sy", 1.0, "1", "SOFA's scale3d y"),
      sz_(this, "sz", 1.0, "1", "SOFA's scale3d z"),
      rx_(this, "rx", 0.0, "deg", "SOFA's rotation x"),
      ry_(this, "ry", 0.0, "deg", "SOFA's rotation y"),
      rz_(this, "rz", 0.0, "deg", "SOFA's rotation z"),
      dx_(this, "dx", 0.0, "m", "SOFA's translation x"),
      dy_(this, "dy", 0.0, "m", "SOFA's translation y"),
      dz_(this, "dz", 0.0, "m", "SOFA's translation z"),
      rx2_(this, "rx2", 0.0, "deg", "SOFA's rotation2 x"),
      ry2_(this, "ry2", 0.0, "deg", "SOFA's rotation2 y"),
      rz2_(this, "rz2", 0.0, "deg", "SOFA's rotation2 z"),
      dx2_(this, "dx2", 0.0, "m", "SOFA's translation2 x"),
      dy2_(this, "dy2", 0.0, "m", "SOFA's translation2 y"),
      dz2_(this, "dz2", 0.0, "m", "SOFA's translation2 z") {
  this->addFieldAlias(&rest_position_, "restPosition");
}

template <class DataTypes>
bool MechanicalObject<DataTypes>::transformVector(const Data<Vec3>& vector,
                                                  std::array<const Data<double>*, 3> parts,
                                                  double absent, Vec3& out) {
  out = *vector;
  const bool any = parts[0]->isSet() || parts[1]->isSet() || parts[2]->isSet();
  if (!any) return true;
  if (vector.isSet()) {
    this->error(vector, "given together with " + parts[0]->name() + "/" + parts[1]->name() + "/" +
                            parts[2]->name() + ": give one form");
    return false;
  }
  // As SOFA: the parts not given take the identity's value.
  for (int i = 0; i < 3; ++i) out[i] = parts[i]->isSet() ? **parts[i] : absent;
  return true;
}

template <class DataTypes>
void MechanicalObject<DataTypes>::init() {
  std::vector<Coord> x = *position_;
  if (x.empty()) {
    if (size_.isSet()) {
      x.assign(*size_, zeroCoord<Coord>());
    } else if (auto* topology =
                   *use_topology_ ? this->node()->template get<BaseTopology>() : nullptr) {
      x = fromPoints<Coord>(topology->positions());
    }
  } else if (size_.isSet() && *size_ != x.size()) {
    this->error(size_, "size " + std::to_string(*size_) + " does not match the " +
                           std::to_string(x.size()) + " positions given");
  }
  const Index n = static_cast<Index>(x.size());
  // SOFA writes zero vectors of any length in the scenes it saves ("0 0 0" for every object):
  // all-zero velocities or external forces mean no velocity, no force, whatever their count.
  auto allZero = [](const std::vector<Deriv>& list) {
    for (const auto& d : list)
      if (!d.isZero(0)) return false;
    return true;
  };
  const bool zero_velocity = allZero(*velocity_);
  if (!velocity_->empty() && velocity_->size() != n && !zero_velocity) {
    this->error(velocity_, "expected " + std::to_string(n) +
                               " velocities (one per position), got " +
                               std::to_string(velocity_->size()));
  }
  if (!rest_position_->empty() && rest_position_->size() != n) {
    this->error(rest_position_, "expected " + std::to_string(n) +
                                    " rest positions (one per position), got " +
                                    std::to_string(rest_position_->size()));
  }
  if (!allZero(*external_force_)) {
    this->error(external_force_, "not supported: use a ConstantForceField");
  }
  if (this->errorCount() > 0) return;

  Vec3 scale, rotation_degrees, translation, rotation2_degrees, translation2;
  if (uniform_scale_.isSet() && (scale_.isSet() || sx_.isSet() || sy_.isSet() || sz_.isSet())) {
    this->error(uniform_scale_, "given together with scale3d or sx/sy/sz: give one form");
    return;
  }
  if (!transformVector(scale_, {&sx_, &sy_, &sz_}, 1.0, scale) ||
      !transformVector(rotation_, {&rx_, &ry_, &rz_}, 0.0, rotation_degrees) ||
      !transformVector(translation_, {&dx_, &dy_, &dz_}, 0.0, translation) ||
      !transformVector(rotation2_, {&rx2_, &ry2_, &rz2_}, 0.0, rotation2_degrees) ||
      !transformVector(translation2_, {&dx2_, &dy2_, &dz2_}, 0.0, translation2))
    return;
  if (uniform_scale_.isSet()) scale = Vec3::Constant(*uniform_scale_);

  if (scale != Vec3::Ones() || rotation_degrees != Vec3::Zero() || translation != Vec3::Zero()) {
    const Quat rotation = rotationFromEulerDegrees(rotation_degrees);
    for (auto& p : x) transform(p, scale, rotation, translation);
  }
  // SOFA takes the rest positions after the transform, scaled by restScale about the origin.
  std::vector<Coord> rest = *rest_position_;
  if (rest.empty()) {
    rest = x;
    if (*rest_scale_ != 1.0)
      for (auto& p : rest)
        transform(p, Vec3::Constant(*rest_scale_), Quat::Identity(), Vec3::Zero());
  }
  if (rotation2_degrees != Vec3::Zero() || translation2 != Vec3::Zero()) {
    const Quat rotation2 = rotationFromEulerDegrees(rotation2_degrees);
    for (auto& p : x) transform(p, Vec3::Ones(), rotation2, translation2);
  }
  initial_x_ = x;
  x0_ = rest;
  x_ = initial_x_;
  for (auto& v : vecs_) v.assign(n, Deriv::Zero());
  if (!velocity_->empty() && !zero_velocity)
    vecs_[static_cast<int>(DerivVec::kVelocity)] = *velocity_;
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
