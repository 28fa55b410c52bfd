#include "components/forcefield/spring_force_field.h"

#include "framework/state_access.h"

namespace haystack::components {

SpringForceField::SpringForceField()
    : SpringForceField(Meaning{"N/m", "spring stiffness: one value or one per spring", "N.s/m",
                               "damping along the spring: one or one per spring"}) {}

SpringForceField::SpringForceField(const Meaning& meaning)
    : stiffness_(this, "stiffness", {100.0}, meaning.stiffness_unit, meaning.stiffness_help,
                 check::nonNegativeNumbers),
      damping_(this, "damping", {5.0}, meaning.damping_unit, meaning.damping_help,
               check::nonNegativeNumbers),
      spring_list_(this, "spring", {}, "",
                   "SOFA's spring list: \"a b ks kd L\" per spring (N/m, N.s/m, m)"),
      indices1_(this, "indices1", {}, "", "first node of each spring (in object1)"),
      indices2_(this, "indices2", {}, "", "second node of each spring (in object2)"),
      lengths_(this, "lengths", {}, "m", "rest lengths: one or one per spring (empty: at rest)",
               check::nonNegativeNumbers),
      object1_(this, "object1", "MechanicalObject<Vec3d>", "state of the first nodes"),
      object2_(this, "object2", "MechanicalObject<Vec3d>", "state of the second nodes") {
  // SOFA's names of these fields.
  addFieldAlias(&indices1_, "springsIndices1");
  addFieldAlias(&indices2_, "springsIndices2");
  addFieldAlias(&lengths_, "length");
}

void SpringForceField::init() {
  springs_.clear();
  if (!object1_) findState<Vec3Types>(*this, object1_);
  if (!object2_) object2_.set(object1_.get());
}

void SpringForceField::bwdInit() {
  springs_.clear();
  if (!object1_ || !object2_) return;
  std::vector<Spring> springs;
  if (!makeSprings(springs)) return;
  for (const auto& s : springs) {
    if (s.a >= object1_->size() || s.b >= object2_->size()) {
      error("spring " + std::to_string(s.a) + "-" + std::to_string(s.b) +
            " refers to a node out of range (" + std::to_string(object1_->size()) + " and " +
            std::to_string(object2_->size()) + " nodes)");
      return;
    }
  }
  springs_ = std::move(springs);
}

bool SpringForceField::makeSprings(std::vector<Spring>& springs) {
  if (spring_list_.isSet()) {
    if (indices1_.isSet() || indices2_.isSet()) {
      error(spring_list_, "give springs either as 'spring' or as 'indices1'/'indices2', not both");
      return false;
    }
    const auto& v = *spring_list_;
    if (v.size() % 5 != 0) {
      error(spring_list_, "expected 5 numbers per spring (a b ks kd L), got " +
                              std::to_string(v.size()) + " numbers");
      return false;
    }
    for (std::size_t k = 0; k < v.size(); k += 5) {
      for (int j = 0; j < 2; ++j) {
        if (v[k + j] < 0 || v[k + j] != static_cast<double>(static_cast<Index>(v[k + j]))) {
          error(spring_list_, "spring " + std::to_string(k / 5 + 1) +
                                  ": node indices must be non-negative integers");
          return false;
        }
      }
      if (v[k + 2] < 0 || v[k + 3] < 0 || v[k + 4] < 0) {
        error(spring_list_, "spring " + std::to_string(k / 5 + 1) +
                                ": stiffness, damping and length must be non-negative");
        return false;
      }
      springs.push_back(
          {static_cast<Index>(v[k]), static_cast<Index>(v[k + 1]), v[k + 2], v[k + 3], v[k + 4]});
    }
    return true;
  }
  const auto& i1 = *indices1_;
  const auto& i2 = *indices2_;
  if (i1.size() != i2.size()) {
    error(indices2_, "expected as many indices as indices1 (" + std::to_string(i1.size()) +
                         "), got " + std::to_string(i2.size()));
    return false;
  }
  const std::size_t n = i1.size();
  auto per_spring = [&](const Data<std::vector<double>>& d, std::vector<double>& out) {
    if (d->size() == 1) {
      out.assign(n, d->front());
    } else if (d->size() == n) {
      out = *d;
    } else if (!(d->empty() && &d == &lengths_)) {
      error(d, "expected 1 value or " + std::to_string(n) + " (one per spring), got " +
                   std::to_string(d->size()));
      return false;
    }
    return true;
  };
  std::vector<double> ks, kd, lengths;
  if (!per_spring(stiffness_, ks) || !per_spring(damping_, kd) || !per_spring(lengths_, lengths))
    return false;
  for (std::size_t k = 0; k < n; ++k) {
    if (i1[k] >= object1_->size() || i2[k] >= object2_->size()) {
      error(indices1_, "spring " + std::to_string(k + 1) + " (" + std::to_string(i1[k]) + ", " +
                           std::to_string(i2[k]) + ") refers to a node out of range");
      return false;
    }
    const double rest =
        lengths.empty() ? (object2_->x0()[i2[k]] - object1_->x0()[i1[k]]).norm() : lengths[k];
    springs.push_back({i1[k], i2[k], ks[k], kd[k], rest});
  }
  return true;
}

std::vector<BaseMechanicalState*> SpringForceField::states() const {
  if (object1_.get() == object2_.get()) return {object1_.get()};
  return {object1_.get(), object2_.get()};
}

void SpringForceField::addForce() {
  const auto& x1 = object1_->x();
  const auto& x2 = object2_->x();
  const auto& v1 = object1_->v();
  const auto& v2 = object2_->v();
  auto& f1 = object1_->f();
  auto& f2 = object2_->f();
  for (const auto& s : springs_) {
    const Vec3 d = x2[s.b] - x1[s.a];
    const double l = d.norm();
    if (l <= 0) continue;  // coincident nodes: no direction, no force
    const Vec3 u = d / l;
    const double magnitude =
        s.stiffness * (l - s.rest_length) + s.damping * (v2[s.b] - v1[s.a]).dot(u);
    f1[s.a] += magnitude * u;
    f2[s.b] -= magnitude * u;
  }
}

Mat3 SpringForceField::stiffnessBlock(const Spring& s) const {
  const Vec3 d = object2_->x()[s.b] - object1_->x()[s.a];
  const double l = d.norm();
  if (l <= 0) return s.stiffness * Mat3::Identity();
  const Vec3 u = d / l;
  const Mat3 uu = u * u.transpose();
  return s.stiffness * (uu + (1.0 - s.rest_length / l) * (Mat3::Identity() - uu));
}

void SpringForceField::addDForce(double kFactor, double bFactor) {
  const auto& dx1 = object1_->vec(DerivVec::kDx);
  const auto& dx2 = object2_->vec(DerivVec::kDx);
  auto& df1 = object1_->vec(DerivVec::kDf);
  auto& df2 = object2_->vec(DerivVec::kDf);
  for (const auto& s : springs_) {
    const Vec3 rel = dx2[s.b] - dx1[s.a];
    Vec3 df = kFactor * (stiffnessBlock(s) * rel);
    if (bFactor != 0 && s.damping != 0) {
      const Vec3 d = object2_->x()[s.b] - object1_->x()[s.a];
      const double l = d.norm();
      if (l > 0) {
        const Vec3 u = d / l;
        df += bFactor * s.damping * u.dot(rel) * u;
      }
    }
    df1[s.a] += df;
    df2[s.b] -= df;
  }
}

void SpringForceField::addToMatrix(MatrixAccumulator& matrix, double kFactor, double bFactor) {
  const long o1 = matrix.offset(object1_.get());
  const long o2 = matrix.offset(object2_.get());
  if (o1 < 0 || o2 < 0) return;
  for (const auto& s : springs_) {
    Mat3 k = kFactor * stiffnessBlock(s);
    if (bFactor != 0 && s.damping != 0) {
      const Vec3 d = object2_->x()[s.b] - object1_->x()[s.a];
      const double l = d.norm();
      if (l > 0) {
        const Vec3 u = d / l;
        k += bFactor * s.damping * u * u.transpose();
      }
    }
    // ∂f_a/∂x_a = −k, ∂f_a/∂x_b = k, ∂f_b/∂x_a = k, ∂f_b/∂x_b = −k
    const Index ra = static_cast<Index>(o1) + 3 * s.a;
    const Index rb = static_cast<Index>(o2) + 3 * s.b;
    matrix.add(ra, ra, Mat3(-k));
    matrix.add(ra, rb, k);
    matrix.add(rb, ra, k);
    matrix.add(rb, rb, Mat3(-k));
  }
}

double SpringForceField::potentialEnergy() const {
  double e = 0;
  for (const auto& s : springs_) {
    const double l = (object2_->x()[s.b] - object1_->x()[s.a]).norm();
    e += 0.5 * s.stiffness * (l - s.rest_length) * (l - s.rest_length);
  }
  return e;
}

}  // namespace haystack::components
