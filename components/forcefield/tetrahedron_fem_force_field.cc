#include "components/forcefield/tetrahedron_fem_force_field.h"

#include <cmath>
#include <cstdio>

#include <Eigen/LU>
#include <Eigen/SVD>

#include "framework/node.h"
#include "framework/state_access.h"

namespace haystack::components {

namespace {

using Vec12 = Eigen::Matrix<double, 12, 1>;
using Mat12 = Eigen::Matrix<double, 12, 12>;

Mat3 skew(const Vec3& w) {
  Mat3 s;
  s << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return s;
}

Vec3 axial(const Mat3& a) { return Vec3(a(2, 1), a(0, 2), a(1, 0)); }

/// SOFA's element frame: x along the first edge, z normal to the first two edges, y = z × x.
/// Rows are the axes, so frame·(p − p0) gives local coordinates.
Mat3 edgeFrame(const Vec3& p0, const Vec3& p1, const Vec3& p2) {
  const Vec3 e1 = (p1 - p0).normalized();
  const Vec3 e3 = (p1 - p0).cross(p2 - p0).normalized();
  Mat3 frame;
  frame.row(0) = e1;
  frame.row(1) = e3.cross(e1);
  frame.row(2) = e3;
  return frame;
}

/// The orthogonal factor P of M = P S (S symmetric positive semi-definite): U Vᵀ of M's SVD; a
/// reflection when det M < 0.
Mat3 polarRotation(const Mat3& m) {
  Eigen::JacobiSVD<Mat3> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return svd.matrixU() * svd.matrixV().transpose();
}

/// Applies a 3x3 matrix to each node block of an element vector.
Vec12 blockApply(const Mat3& r, const Vec12& v) {
  Vec12 out;
  for (int i = 0; i < 4; ++i) out.segment<3>(3 * i) = r * v.segment<3>(3 * i);
  return out;
}

}  // namespace

LameCoefficients lameCoefficients(double e, double nu) {
  return {e * nu / ((1 + nu) * (1 - 2 * nu)), e / (2 * (1 + nu))};
}

Eigen::Matrix<double, 6, 6> isotropicElasticity(double e, double nu) {
  const auto [lambda, mu] = lameCoefficients(e, nu);
  Eigen::Matrix<double, 6, 6> d = Eigen::Matrix<double, 6, 6>::Zero();
  d.topLeftCorner<3, 3>().setConstant(lambda);
  d.topLeftCorner<3, 3>().diagonal().array() += 2 * mu;
  d.bottomRightCorner<3, 3>().diagonal().setConstant(mu);
  return d;
}

TetrahedronFEMForceField::TetrahedronFEMForceField()
    : young_modulus_(this, "youngModulus", {5000.0}, "Pa",
                     "Young's modulus: one value, or one per tetrahedron", check::positiveNumbers),
      poisson_ratio_(this, "poissonRatio", 0.45, "1", "Poisson's ratio", check::poissonRatio),
      method_(this, "method", FemMethod::kLarge, "",
              "small (linear), large (corotational, SOFA's edge frame), polar or svd"),
      tangent_(this, "tangent", FemTangent::kCorotated, "",
               "stiffness given to solvers: corotated (R K0 Rt, as SOFA) or exact"),
      compute_global_matrix_(this, "computeGlobalMatrix", false, "",
                             "SOFA's flag; accepted, the matrix is always available"),
      mstate_(this, "mstate", "MechanicalObject<Vec3d>", "the state (default: the node's)"),
      topology_(this, "topology", "topology container with tetrahedra",
                "the mesh (default: the node's)") {}

void TetrahedronFEMForceField::init() {
  inversion_warned_ = false;
  elements_.clear();
  auto* state = findState<Vec3Types>(*this, mstate_);
  if (!state) return;
  if (!findTopology(*this, topology_)) {
    error("no topology with tetrahedra in this node or above");
    return;
  }
  const auto& tetrahedra = topology_->tetrahedra();
  if (tetrahedra.empty()) {
    error("the topology " + topology_->path() + " has no tetrahedra");
    return;
  }
  const auto& young = *young_modulus_;
  if (young.size() != 1 && young.size() != tetrahedra.size()) {
    error(young_modulus_, "expected 1 value or " + std::to_string(tetrahedra.size()) +
                              " (one per tetrahedron), got " + std::to_string(young.size()));
    return;
  }
  const auto& x0 = state->x0();
  elements_.reserve(tetrahedra.size());
  for (std::size_t t = 0; t < tetrahedra.size(); ++t) {
    Element e;
    for (int i = 0; i < 4; ++i) {
      e.nodes[i] = tetrahedra[t][i];
      if (e.nodes[i] >= x0.size()) {
        error("tetrahedron " + std::to_string(t) + " refers to node " + std::to_string(e.nodes[i]) +
              " but " + state->path() + " has " + std::to_string(x0.size()) + " nodes");
        return;
      }
      e.rest[i] = x0[e.nodes[i]];
    }
    Mat3 dm;
    dm << e.rest[1] - e.rest[0], e.rest[2] - e.rest[0], e.rest[3] - e.rest[0];
    const double volume = dm.determinant() / 6.0;
    const double scale = std::max({dm.col(0).norm(), dm.col(1).norm(), dm.col(2).norm()});
    if (!(std::abs(volume) > 1e-12 * scale * scale * scale)) {
      error("tetrahedron " + std::to_string(t) + " is degenerate (volume " +
            std::to_string(volume) + " m^3)");
      return;
    }
    e.rest_inverse = dm.inverse();
    e.rest_frame = edgeFrame(e.rest[0], e.rest[1], e.rest[2]);
    e.rest_polar = polarRotation(dm);
    // Shape-function gradients: rows of Dm⁻¹ for nodes 1..3, minus their sum for node 0.
    std::array<Vec3, 4> g;
    for (int i = 0; i < 3; ++i) g[i + 1] = e.rest_inverse.row(i).transpose();
    g[0] = -(g[1] + g[2] + g[3]);
    Eigen::Matrix<double, 6, 12> b = Eigen::Matrix<double, 6, 12>::Zero();
    for (int i = 0; i < 4; ++i) {
      const int c = 3 * i;
      b(0, c) = g[i].x();
      b(1, c + 1) = g[i].y();
      b(2, c + 2) = g[i].z();
      b(3, c) = g[i].y();
      b(3, c + 1) = g[i].x();
      b(4, c + 1) = g[i].z();
      b(4, c + 2) = g[i].y();
      b(5, c) = g[i].z();
      b(5, c + 2) = g[i].x();
    }
    const double e_t = young.size() == 1 ? young[0] : young[t];
    e.k0 = std::abs(volume) * b.transpose() * isotropicElasticity(e_t, *poisson_ratio_) * b;
    e.gradients = g;
    e.volume = std::abs(volume);
    const LameCoefficients lame = lameCoefficients(e_t, *poisson_ratio_);
    e.lambda = lame.lambda;
    e.mu = lame.mu;
    elements_.push_back(e);
  }
  rotations_.assign(elements_.size(), Mat3::Identity());
}

Vec12 TetrahedronFEMForceField::restStiffnessTimes(const Element& e, const Vec12& u) {
  // Displacement gradient G = Σ u_i g_iᵀ, strain ε = (G + Gᵀ)/2, stress σ = λ tr(ε) I + 2μ ε,
  // nodal forces V σ g_i: Bᵀ D B u written out (D in Voigt form with engineering shear strains).
  Mat3 grad = Mat3::Zero();
  for (int i = 0; i < 4; ++i) grad.noalias() += u.segment<3>(3 * i) * e.gradients[i].transpose();
  const Mat3 strain = 0.5 * (grad + grad.transpose());
  Mat3 stress = 2 * e.mu * strain;
  stress.diagonal().array() += e.lambda * strain.trace();
  Vec12 out;
  for (int i = 0; i < 4; ++i) out.segment<3>(3 * i) = e.volume * (stress * e.gradients[i]);
  return out;
}

void TetrahedronFEMForceField::saveState(StateArchive& out) const { out.save(rotations_); }

void TetrahedronFEMForceField::restoreState(const StateArchive& in) {
  in.restore(rotations_);
  HAYSTACK_ASSERT(rotations_.size() == elements_.size(),
                  "restoring the rotations of " + std::to_string(rotations_.size()) +
                      " elements into " + path() + " (a state of another scene)");
}

std::array<Vec3, 4> TetrahedronFEMForceField::elementPositions(const Element& e) const {
  const auto& x = mstate_->x();
  return {x[e.nodes[0]], x[e.nodes[1]], x[e.nodes[2]], x[e.nodes[3]]};
}

Mat3 TetrahedronFEMForceField::computeRotation(const Element& e,
                                               const std::array<Vec3, 4>& x) const {
  switch (*method_) {
    case FemMethod::kSmall:
      return Mat3::Identity();
    case FemMethod::kLarge:
      return edgeFrame(x[0], x[1], x[2]).transpose() * e.rest_frame;
    case FemMethod::kPolar:
    case FemMethod::kSvd: {
      Mat3 ds;
      ds << x[1] - x[0], x[2] - x[0], x[3] - x[0];
      if (svdBranch(e, ds)) {
        // An inverted or flat element: the rotation of F's SVD, the axis of the smallest
        // stretch flipped so that R stays a rotation.
        Eigen::JacobiSVD<Mat3> svd(ds * e.rest_inverse, Eigen::ComputeFullU | Eigen::ComputeFullV);
        Mat3 u = svd.matrixU();
        const Mat3 v = svd.matrixV();
        if ((u * v.transpose()).determinant() < 0) u.col(2) *= -1;
        return u * v.transpose();
      }
      // SOFA's: the polar rotation of the current edges times that of the rest edges (which is
      // not the polar rotation of F = Ds Dm⁻¹ when the rest element is not a scaled rotation of
      // the current one); a reflection for an element inverted against its rest shape.
      return polarRotation(ds) * e.rest_polar.transpose();
    }
  }
  return Mat3::Identity();
}

Mat3 TetrahedronFEMForceField::rotationDerivative(const Element& e, const std::array<Vec3, 4>& x,
                                                  const Mat3& rotation, const Vec12& dx) const {
  switch (*method_) {
    case FemMethod::kSmall:
      return Mat3::Zero();
    case FemMethod::kLarge: {
      // Q = Fcᵀ F0 with Fc the current edge frame (rows e1, e2, e3): dQ = dFcᵀ F0.
      const Vec3 a = x[1] - x[0], b = x[2] - x[0];
      const Vec3 da = dx.segment<3>(3) - dx.segment<3>(0);
      const Vec3 db = dx.segment<3>(6) - dx.segment<3>(0);
      const Vec3 e1 = a.normalized();
      const Vec3 n = a.cross(b);
      const Vec3 e3 = n.normalized();
      const Vec3 de1 = (Mat3::Identity() - e1 * e1.transpose()) * da / a.norm();
      const Vec3 de3 =
          (Mat3::Identity() - e3 * e3.transpose()) * (da.cross(b) + a.cross(db)) / n.norm();
      const Vec3 de2 = de3.cross(e1) + e3.cross(de1);
      Mat3 dframe;
      dframe.row(0) = de1;
      dframe.row(1) = de2;
      dframe.row(2) = de3;
      return dframe.transpose() * e.rest_frame;
    }
    case FemMethod::kPolar:
    case FemMethod::kSvd: {
      // M = P S with S symmetric: dP = P [ω]×, (tr(S) I − S) ω = axial(Pᵀ dM − dMᵀ P); for
      // SOFA's rotation M = Ds, P = R P0 (P0 the rest polar rotation) and dR = dP P0ᵀ; for the
      // svd branch M = F, P = R.
      Mat3 ds, dds;
      ds << x[1] - x[0], x[2] - x[0], x[3] - x[0];
      dds << dx.segment<3>(3) - dx.segment<3>(0), dx.segment<3>(6) - dx.segment<3>(0),
          dx.segment<3>(9) - dx.segment<3>(0);
      const bool of_f = svdBranch(e, ds);
      const Mat3 m = of_f ? Mat3(ds * e.rest_inverse) : ds;
      const Mat3 dm = of_f ? Mat3(dds * e.rest_inverse) : dds;
      const Mat3 p = of_f ? rotation : Mat3(rotation * e.rest_polar);
      const Mat3 s = p.transpose() * m;
      const Mat3 a = s.trace() * Mat3::Identity() - s;
      const Vec3 rhs = axial(p.transpose() * dm - dm.transpose() * p);
      // Singular only when two principal stretches sum to zero (a flattened element).
      const Vec3 w = a.fullPivLu().solve(rhs);
      return of_f ? Mat3(p * skew(w)) : Mat3(p * skew(w) * e.rest_polar.transpose());
    }
  }
  return Mat3::Zero();
}

Vec12 TetrahedronFEMForceField::exactDForce(const Element& e, const std::array<Vec3, 4>& x,
                                            const Mat3& rotation, const Vec12& dx) const {
  // f = −Q K0 d, d_i = Qᵀ x_i − X_i:  df = −dQ K0 d − Q K0 (dQᵀ x + Qᵀ dx).
  Vec12 d, dd;
  const Mat3 dq = rotationDerivative(e, x, rotation, dx);
  for (int i = 0; i < 4; ++i) {
    d.segment<3>(3 * i) = rotation.transpose() * x[i] - e.rest[i];
    dd.segment<3>(3 * i) = dq.transpose() * x[i] + rotation.transpose() * dx.segment<3>(3 * i);
  }
  return -blockApply(dq, restStiffnessTimes(e, d)) -
         blockApply(rotation, restStiffnessTimes(e, dd));
}

void TetrahedronFEMForceField::nodeRotations(std::vector<Mat3>& out) const {
  const std::size_t n = mstate_ ? mstate_->x().size() : 0;
  out.assign(n, Mat3::Zero());
  for (std::size_t t = 0; t < elements_.size(); ++t)
    for (Index node : elements_[t].nodes) out[node] += rotations_[t];
  for (auto& r : out) {
    if (r.isZero()) {
      r.setIdentity();
      continue;
    }
    // The rotation nearest to the sum: its polar factor, by Newton's iteration
    // X <- (X + X^-T) / 2 (quadratic; a sum of nearby rotations is well conditioned), with the
    // SVD as the fallback for a degenerate or reflected sum.
    Mat3 x = r * (std::sqrt(3.0) / r.norm());
    bool converged = false;
    if (x.determinant() > 1e-6) {
      for (int it = 0; it < 20 && !converged; ++it) {
        const Mat3 next = 0.5 * (x + x.inverse().transpose());
        converged = (next - x).squaredNorm() < 1e-28;
        x = next;
      }
    }
    if (!converged) {
      Eigen::JacobiSVD<Mat3> svd(r, Eigen::ComputeFullU | Eigen::ComputeFullV);
      Mat3 u = svd.matrixU();
      if ((u * svd.matrixV().transpose()).determinant() < 0) u.col(2) *= -1;
      x = u * svd.matrixV().transpose();
    }
    r = x;
  }
}

void TetrahedronFEMForceField::onEndStep(double /*time*/, double /*dt*/) {
  if (!mstate_) return;
  std::size_t inverted = 0, first = 0;
  double first_volume = 0;
  for (std::size_t t = 0; t < elements_.size(); ++t) {
    const Element& e = elements_[t];
    const auto x = elementPositions(e);
    Mat3 ds;
    ds << x[1] - x[0], x[2] - x[0], x[3] - x[0];
    // e.volume is |det Dm| / 6; the rest orientation's sign is that of det Dm⁻¹.
    const double volume = ds.determinant() / 6.0;
    if (!(volume * e.rest_inverse.determinant() > 0) && inverted++ == 0) {
      first = t;
      first_volume = volume;
    }
  }
  if (inverted == 0) return;
  const auto x = elementPositions(elements_[first]);
  const Vec3 centre = (x[0] + x[1] + x[2] + x[3]) / 4;
  char where[160];
  std::snprintf(where, sizeof where,
                "first tetrahedron %zu at (%.4g, %.4g, %.4g) m, volume %.3g m^3", first, centre.x(),
                centre.y(), centre.z(), first_volume);
  const std::string what =
      std::to_string(inverted) + (inverted == 1 ? " tetrahedron is" : " tetrahedra are") +
      " inverted after the step (turned inside out against the rest shape; " + where + ")";
  if (*method_ == FemMethod::kSvd) {
    if (!inversion_warned_) warning(what + "; method svd goes on (further ones are not reported)");
    inversion_warned_ = true;
    return;
  }
  error(what +
        ": the loads or the time step are too large for the mesh (method=\"svd\" "
        "recovers from inverted elements)");
}

void TetrahedronFEMForceField::addForce() {
  auto& f = mstate_->f();
  for (std::size_t t = 0; t < elements_.size(); ++t) {
    const Element& e = elements_[t];
    const auto x = elementPositions(e);
    const Mat3 r = computeRotation(e, x);
    rotations_[t] = r;
    Vec12 d;
    for (int i = 0; i < 4; ++i) d.segment<3>(3 * i) = r.transpose() * x[i] - e.rest[i];
    const Vec12 fe = -blockApply(r, restStiffnessTimes(e, d));
    for (int i = 0; i < 4; ++i) f[e.nodes[i]] += fe.segment<3>(3 * i);
  }
}

void TetrahedronFEMForceField::addDForce(double kFactor, double /*bFactor*/) {
  if (kFactor == 0) return;
  const auto& dx = mstate_->vec(DerivVec::kDx);
  auto& df = mstate_->vec(DerivVec::kDf);
  const bool exact = *tangent_ == FemTangent::kExact && *method_ != FemMethod::kSmall;
  const bool small = *method_ == FemMethod::kSmall;
  for (std::size_t t = 0; t < elements_.size(); ++t) {
    const Element& e = elements_[t];
    const Mat3& r = rotations_[t];
    Vec12 dxe;
    for (int i = 0; i < 4; ++i) dxe.segment<3>(3 * i) = dx[e.nodes[i]];
    Vec12 dfe;
    if (exact) {
      dfe = exactDForce(e, elementPositions(e), r, dxe);
    } else if (small) {
      dfe = -restStiffnessTimes(e, dxe);  // R = I
    } else {
      dfe = -blockApply(r, restStiffnessTimes(e, blockApply(r.transpose(), dxe)));
    }
    for (int i = 0; i < 4; ++i) df[e.nodes[i]] += kFactor * dfe.segment<3>(3 * i);
  }
}

void TetrahedronFEMForceField::addToMatrix(MatrixAccumulator& matrix, double kFactor,
                                           double /*bFactor*/) {
  const long base = matrix.offset(mstate_.get());
  if (base < 0 || kFactor == 0) return;
  const bool exact = *tangent_ == FemTangent::kExact && *method_ != FemMethod::kSmall;
  for (std::size_t t = 0; t < elements_.size(); ++t) {
    const Element& e = elements_[t];
    const Mat3& r = rotations_[t];
    Mat12 k;
    if (exact) {
      const auto x = elementPositions(e);
      for (int c = 0; c < 12; ++c) k.col(c) = exactDForce(e, x, r, Vec12::Unit(c));
    } else {
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
          k.block<3, 3>(3 * i, 3 * j) = -r * e.k0.block<3, 3>(3 * i, 3 * j) * r.transpose();
    }
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        matrix.add(static_cast<Index>(base) + 3 * e.nodes[i],
                   static_cast<Index>(base) + 3 * e.nodes[j],
                   Mat3(kFactor * k.block<3, 3>(3 * i, 3 * j)));
  }
}

double TetrahedronFEMForceField::potentialEnergy() const {
  double energy = 0;
  for (const Element& e : elements_) {
    const auto x = elementPositions(e);
    const Mat3 r = computeRotation(e, x);
    Vec12 d;
    for (int i = 0; i < 4; ++i) d.segment<3>(3 * i) = r.transpose() * x[i] - e.rest[i];
    energy += 0.5 * d.dot(restStiffnessTimes(e, d));
  }
  return energy;
}

}  // namespace haystack::components
