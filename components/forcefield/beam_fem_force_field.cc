#include "components/forcefield/beam_fem_force_field.h"

#include <cmath>
#include <sstream>
#include <string>

#include "framework/node.h"
#include "framework/state_access.h"

namespace haystack::components {

namespace {

using Vec12 = Eigen::Matrix<double, 12, 1>;
using Mat3x12 = Eigen::Matrix<double, 3, 12>;

Mat3 skew(const Vec3& w) {
  Mat3 s;
  s << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return s;
}

/// Rotation vector (angle in [0, π]) of a unit quaternion.
Vec3 logMap(Quat q) {
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const Vec3 v = q.vec();
  const double s = v.norm();
  // 2 atan2(s, w) / s, whose limit for s → 0 is 2 / w.
  const double factor = s < 1e-8 ? 2.0 / q.w() : 2.0 * std::atan2(s, q.w()) / s;
  return factor * v;
}

Quat expMap(const Vec3& phi) {
  const double angle = phi.norm();
  if (angle < 1e-12) return Quat(1.0, 0.5 * phi.x(), 0.5 * phi.y(), 0.5 * phi.z()).normalized();
  return Quat(Eigen::AngleAxisd(angle, phi / angle));
}

/// Scalar functions of θ = |φ| in the element's derivatives: with a = (θ/2) / sin(θ/2),
/// A = I + h [φ]², h = (1 − a) / θ² (so that δφ = A Eᵀ (δω_b − δω_a)), and the frame's spin
/// δε = ½ (δω_a + δω_b) − t E[φ]Eᵀ (δω_b − δω_a), t = tan(θ/4) / (2θ); with h'/θ and t'/θ.
/// Taylor series below θ = 0.25, where the closed forms lose digits (truncation < 1e-14).
struct AngleFunctions {
  double h, h_prime_over_theta, t, t_prime_over_theta;
};

AngleFunctions angleFunctions(double theta) {
  AngleFunctions f{};
  const double t2 = theta * theta, t4 = t2 * t2, t6 = t4 * t2, t8 = t4 * t4;
  if (theta < 0.25) {
    f.h = -1.0 / 24 - 7.0 / 5760 * t2 - 31.0 / 967680 * t4 - 127.0 / 154828800 * t6 -
          73.0 / 3503554560 * t8;
    f.h_prime_over_theta = -7.0 / 2880 - 31.0 / 241920 * t2 - 127.0 / 25804800 * t4 -
                           73.0 / 437944320 * t6 - 1414477.0 / 267811710566400 * t8;
    f.t = 1.0 / 8 + t2 / 384 + t4 / 15360 + 17.0 / 10321920 * t6 + 31.0 / 743178240 * t8;
    f.t_prime_over_theta = 1.0 / 192 + t2 / 3840 + 17.0 / 1720320 * t4 + 31.0 / 92897280 * t6 +
                           691.0 / 65399685120 * t8;
    return f;
  }
  const double s = std::sin(0.5 * theta), c = std::cos(0.5 * theta);
  const double a = 0.5 * theta / s;
  const double a_prime = (s - 0.5 * theta * c) / (2 * s * s);
  f.h = (1 - a) / t2;
  f.h_prime_over_theta = (-a_prime / t2 - 2 * (1 - a) / (t2 * theta)) / theta;
  const double tq = std::tan(0.25 * theta);
  f.t = tq / (2 * theta);
  f.t_prime_over_theta = ((1 + tq * tq) / (8 * theta) - tq / (2 * t2)) / theta;
  return f;
}

}  // namespace

double circularShearCoefficient(double nu, double ratio) {
  const double m2 = ratio * ratio;
  const double p = (1 + m2) * (1 + m2);
  return 6 * (1 + nu) * p / ((7 + 6 * nu) * p + (20 + 12 * nu) * m2);
}

Mat12 timoshenkoBeamStiffness(double e, double g, double area, double i, double j, double kappa,
                              double l) {
  Mat12 k = Mat12::Zero();
  const double axial = e * area / l, torsion = g * j / l;
  k(0, 0) = k(6, 6) = axial;
  k(0, 6) = -axial;
  k(3, 3) = k(9, 9) = torsion;
  k(3, 9) = -torsion;
  const double phi = 12 * e * i / (kappa * g * area * l * l);
  const double c = e * i / (l * l * l * (1 + phi));
  // Bending in the xy plane: v (1, 7) and θz (5, 11), v' = θz.
  k(1, 1) = k(7, 7) = 12 * c;
  k(1, 7) = -12 * c;
  k(1, 5) = k(1, 11) = 6 * l * c;
  k(5, 7) = k(7, 11) = -6 * l * c;
  k(5, 5) = k(11, 11) = (4 + phi) * l * l * c;
  k(5, 11) = (2 - phi) * l * l * c;
  // Bending in the xz plane: w (2, 8) and θy (4, 10), w' = −θy.
  k(2, 2) = k(8, 8) = 12 * c;
  k(2, 8) = -12 * c;
  k(2, 4) = k(2, 10) = -6 * l * c;
  k(4, 8) = k(8, 10) = 6 * l * c;
  k(4, 4) = k(10, 10) = (4 + phi) * l * l * c;
  k(4, 10) = (2 - phi) * l * l * c;
  return k.selfadjointView<Eigen::Upper>();
}

struct BeamFEMForceField::Local {
  Mat3 frame;     // E: columns are the element axes (world)
  Vec3 phi;       // φ, relative rotation of b from a (element frame), rad
  Vec3 chord;     // ℓ = Eᵀ (x_b − x_a), m
  Vec3 n, m;      // K_r [u; φ]: conjugate to u (N) and to φ (N·m), element frame
  Vec3 c;         // n × ℓ, N·m
  Vec3 wa, wb;    // ∂W/∂(rotation of a, of b), element frame, N·m
  Mat3 a_matrix;  // A = I + h [φ]²
  AngleFunctions fn;
  double energy;  // W, J
};

BeamFEMForceField::BeamFEMForceField()
    : radius_(this, "radius", 0.1, "m", "outer radius r of the circular section",
              check::positiveNumber),
      radius_inner_(this, "radiusInner", 0.0, "m",
                    "inner radius of a hollow (tube) section, 0 <= radiusInner < radius",
                    check::nonNegativeNumber),
      young_modulus_(this, "youngModulus", 5000.0, "Pa", "Young's modulus E",
                     check::positiveNumber),
      poisson_ratio_(this, "poissonRatio", 0.45, "1",
                     "Poisson's ratio (shear modulus G = E / (2 (1 + nu)))", check::poissonRatio),
      tangent_(this, "tangent", BeamTangent::kCorotated, "",
               "stiffness given to solvers: corotated (material part only, as SOFA; robust), "
               "symmetric (with the geometric stiffness) or exact (not symmetric: LU only)"),
      mstate_(this, "mstate", "MechanicalObject<Rigid3d>", "the frames (default: the node's)"),
      topology_(this, "topology", "topology container with edges (lines)",
                "the beams are its edges (default: the node's topology)") {}

void BeamFEMForceField::init() {
  elements_.clear();
  auto* state = findState<Rigid3Types>(*this, mstate_);
  if (!state) return;
  if (!findTopology(*this, topology_)) {
    error("no topology with edges (lines) in this node or above");
    return;
  }
  const auto& edges = topology_->edges();
  if (edges.empty()) {
    error("the topology " + topology_->path() + " has no edges: the beams are its lines");
    return;
  }
  const double r = *radius_, ri = *radius_inner_;
  if (!(ri < r)) {
    std::ostringstream message;  // 6 digits, as written in scenes: 0.0007 rather than 7e-04
    message << "must be smaller than radius (" << r << " m), got " << ri;
    error(radius_inner_, message.str());
    return;
  }
  const double e_mod = *young_modulus_, nu = *poisson_ratio_;
  shear_modulus_ = e_mod / (2 * (1 + nu));
  area_ = EIGEN_PI * (r * r - ri * ri);
  moment_of_area_ = EIGEN_PI * (r * r * r * r - ri * ri * ri * ri) / 4;
  kappa_ = circularShearCoefficient(nu, ri / r);

  const auto& x0 = state->x0();
  // (0, −φ/2, u, φ/2) from (u, φ): local displacements that differ from the nodes' by a rigid
  // motion, so K_l gives the element's energy from them.
  Eigen::Matrix<double, 12, 6> s = Eigen::Matrix<double, 12, 6>::Zero();
  s.block<3, 3>(3, 3) = -0.5 * Mat3::Identity();
  s.block<3, 3>(6, 0) = Mat3::Identity();
  s.block<3, 3>(9, 3) = 0.5 * Mat3::Identity();
  elements_.reserve(edges.size());
  for (std::size_t t = 0; t < edges.size(); ++t) {
    const Index a = edges[t][0], b = edges[t][1];
    const std::string name =
        "edge " + std::to_string(t) + " (" + std::to_string(a) + ", " + std::to_string(b) + ")";
    for (Index v : {a, b})
      if (v >= x0.size()) {
        error(name + " refers to node " + std::to_string(v) + ", but " + state->path() + " has " +
              std::to_string(x0.size()) + " nodes");
        elements_.clear();
        return;
      }
    if (a == b) {
      error(name + " joins a node to itself");
      elements_.clear();
      return;
    }
    Element el;
    el.a = a;
    el.b = b;
    const Vec3 chord = x0[b].center - x0[a].center;
    el.length = chord.norm();
    if (!(el.length > 0)) {
      error(name + " has zero length: its nodes are at the same rest position");
      elements_.clear();
      return;
    }
    // Rest element frame: node a's rest frame turned by the smallest rotation that puts its x
    // axis on the chord (the identity when the frames point along the beam, as in SOFA).
    const Quat& ra = x0[a].orientation;
    const Quat turn = Quat::FromTwoVectors(ra * Vec3::UnitX(), chord / el.length);
    const Quat frame = (turn * ra).normalized();
    el.offset_a = (ra.conjugate() * frame).normalized();
    el.offset_b = (x0[b].orientation.conjugate() * frame).normalized();
    const Mat12 kl = timoshenkoBeamStiffness(e_mod, shear_modulus_, area_, moment_of_area_,
                                             2 * moment_of_area_, kappa_, el.length);
    el.k_reduced = s.transpose() * kl * s;
    elements_.push_back(el);
  }
  tangents_.assign(elements_.size(), Mat12::Zero());
  tangents_dirty_ = true;
}

void BeamFEMForceField::saveState(StateArchive& out) const {
  out.save(tangents_);
  out.save(tangents_dirty_);
}

void BeamFEMForceField::restoreState(const StateArchive& in) {
  in.restore(tangents_);
  in.restore(tangents_dirty_);
}

Mat12 BeamFEMForceField::localStiffness(Index e) const {
  return timoshenkoBeamStiffness(*young_modulus_, shear_modulus_, area_, moment_of_area_,
                                 2 * moment_of_area_, kappa_, elements_[e].length);
}

BeamFEMForceField::Local BeamFEMForceField::evaluate(const Element& e) const {
  const auto& x = mstate_->x();
  const Rigid3& pa = x[e.a];
  const Rigid3& pb = x[e.b];
  const Quat qa = pa.orientation * e.offset_a;
  const Quat qb = pb.orientation * e.offset_b;
  Local s;
  s.phi = logMap(qa.conjugate() * qb);
  s.frame = (qa * expMap(0.5 * s.phi)).toRotationMatrix();
  s.chord = s.frame.transpose() * (pb.center - pa.center);
  Vec6 g;
  g.head<3>() = s.chord - e.length * Vec3::UnitX();
  g.tail<3>() = s.phi;
  const Vec6 k = e.k_reduced * g;
  s.n = k.head<3>();
  s.m = k.tail<3>();
  s.energy = 0.5 * g.dot(k);
  s.fn = angleFunctions(s.phi.norm());
  const Mat3 phi_x = skew(s.phi);
  s.a_matrix = Mat3::Identity() + s.fn.h * phi_x * phi_x;
  s.c = s.n.cross(s.chord);
  const Vec3 twist = s.fn.t * s.c.cross(s.phi);
  const Vec3 am = s.a_matrix * s.m;
  s.wa = 0.5 * s.c + twist - am;
  s.wb = 0.5 * s.c - twist + am;
  return s;
}

Mat12 BeamFEMForceField::tangent(const Element& e, const Local& s) const {
  // Increments z = (δx_a, δω_a, δx_b, δω_b), world; their first-order effect on the measures,
  // as 3x12 matrices (element frame): p = Eᵀ (δx_b − δx_a), α = Eᵀ δω_a, β = Eᵀ δω_b,
  //   δφ = A (β − α),   δε = ½ (α + β) − t [φ] (β − α)   (the frame's spin),
  //   δu = p + [ℓ] δε,  δ(n, m) = K_r δ(u, φ).
  const Mat3 et = s.frame.transpose();
  Mat3x12 p = Mat3x12::Zero(), alpha = Mat3x12::Zero(), beta = Mat3x12::Zero();
  p.block<3, 3>(0, 0) = -et;
  p.block<3, 3>(0, 6) = et;
  alpha.block<3, 3>(0, 3) = et;
  beta.block<3, 3>(0, 9) = et;
  const Mat3 phi_x = skew(s.phi);
  const Mat3x12 relative = beta - alpha;
  const Mat3x12 dphi = s.a_matrix * relative;
  const Mat3x12 deps = 0.5 * (alpha + beta) - s.fn.t * phi_x * relative;
  const Mat3x12 du = p + skew(s.chord) * deps;
  const auto& kr = e.k_reduced;
  const Mat3x12 dn = kr.block<3, 3>(0, 0) * du + kr.block<3, 3>(0, 3) * dphi;
  const Mat3x12 dm = kr.block<3, 3>(3, 0) * du + kr.block<3, 3>(3, 3) * dphi;

  Mat12 k;
  if (*tangent_ == BeamTangent::kCorotated) {
    // The gradient is Bᵀ K_r (u, φ) with B = ∂(u, φ)/∂z; keep Bᵀ K_r B.
    Eigen::Matrix<double, 6, 12> b;
    b << du, dphi;
    k = -b.transpose() * kr * b;
    return k;
  }
  // Derivatives of w_a = ½c + t (c×φ) − A m and w_b = ½c − t (c×φ) + A m, c = n × ℓ.
  const Mat3x12 dc = skew(s.n) * du - skew(s.chord) * dn;
  const Eigen::Matrix<double, 1, 12> dt = s.fn.t_prime_over_theta * s.phi.transpose() * dphi;
  const Eigen::Matrix<double, 1, 12> dh = s.fn.h_prime_over_theta * s.phi.transpose() * dphi;
  const Vec3 c_phi = s.c.cross(s.phi);
  const Mat3x12 dc_phi = -phi_x * dc + skew(s.c) * dphi;
  const Mat3x12 dam = (phi_x * phi_x * s.m) * dh -
                      s.fn.h * (skew(s.phi.cross(s.m)) + phi_x * skew(s.m)) * dphi +
                      s.a_matrix * dm;
  const Mat3x12 dwb = 0.5 * dc - c_phi * dt - s.fn.t * dc_phi + dam;
  const Mat3x12 dwa = 0.5 * dc + c_phi * dt + s.fn.t * dc_phi - dam;
  // The gradient: (−E n, E w_a, E n, E w_b); δ(E v) = E (δv − [v] δε). K = −δ(gradient).
  const Mat3& frame = s.frame;
  const Mat3x12 dgx = frame * (dn - skew(s.n) * deps);
  k.block<3, 12>(0, 0) = dgx;
  k.block<3, 12>(3, 0) = -frame * (dwa - skew(s.wa) * deps);
  k.block<3, 12>(6, 0) = -dgx;
  k.block<3, 12>(9, 0) = -frame * (dwb - skew(s.wb) * deps);
  if (*tangent_ == BeamTangent::kSymmetric) {
    const Mat12 full = k;
    k = 0.5 * (full + full.transpose());
  }
  return k;
}

void BeamFEMForceField::addForce() {
  auto& f = mstate_->f();
  for (const Element& e : elements_) {
    const Local s = evaluate(e);
    const Vec3 force = s.frame * s.n;
    f[e.a].head<3>() += force;
    f[e.a].tail<3>() -= s.frame * s.wa;
    f[e.b].head<3>() -= force;
    f[e.b].tail<3>() -= s.frame * s.wb;
  }
  tangents_dirty_ = true;
}

void BeamFEMForceField::updateTangents() {
  if (!tangents_dirty_) return;
  tangents_.resize(elements_.size());
  for (std::size_t i = 0; i < elements_.size(); ++i)
    tangents_[i] = tangent(elements_[i], evaluate(elements_[i]));
  tangents_dirty_ = false;
}

void BeamFEMForceField::addDForce(double kFactor, double /*bFactor*/) {
  if (kFactor == 0 || elements_.empty()) return;
  updateTangents();
  const auto& dx = mstate_->vec(DerivVec::kDx);
  auto& df = mstate_->vec(DerivVec::kDf);
  for (std::size_t i = 0; i < elements_.size(); ++i) {
    const Element& e = elements_[i];
    Vec12 d;
    d << dx[e.a], dx[e.b];
    const Vec12 out = kFactor * (tangents_[i] * d);
    df[e.a] += out.head<6>();
    df[e.b] += out.tail<6>();
  }
}

void BeamFEMForceField::addToMatrix(MatrixAccumulator& matrix, double kFactor, double /*bFactor*/) {
  const long base = matrix.offset(mstate_.get());
  if (base < 0 || kFactor == 0 || elements_.empty()) return;
  updateTangents();
  for (std::size_t i = 0; i < elements_.size(); ++i) {
    const Element& e = elements_[i];
    const Index nodes[2] = {e.a, e.b};
    for (int bi = 0; bi < 4; ++bi)
      for (int bj = 0; bj < 4; ++bj) {
        const Index row = static_cast<Index>(base) + 6 * nodes[bi / 2] + 3 * (bi % 2);
        const Index col = static_cast<Index>(base) + 6 * nodes[bj / 2] + 3 * (bj % 2);
        matrix.add(row, col, Mat3(kFactor * tangents_[i].block<3, 3>(3 * bi, 3 * bj)));
      }
  }
}

double BeamFEMForceField::potentialEnergy() const {
  double energy = 0;
  for (const Element& e : elements_) energy += evaluate(e).energy;
  return energy;
}

}  // namespace haystack::components
