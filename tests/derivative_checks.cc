#include "tests/derivative_checks.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <unordered_map>

#include <Eigen/Eigenvalues>
#include <Eigen/Sparse>

#include "framework/constraint_set.h"
#include "framework/matrix_accumulator.h"
#include "framework/state_types.h"

namespace haystack::testing {

namespace {

/// Positions and velocities of one state, to put back after a perturbation.
struct Saved {
  std::vector<Vec3> x3;
  std::vector<Rigid3> x6;
  Eigen::VectorXd v;
};

Saved save(BaseMechanicalState* s) {
  Saved out;
  if (auto* t = dynamic_cast<Vec3State*>(s)) out.x3 = t->x();
  if (auto* t = dynamic_cast<Rigid3State*>(s)) out.x6 = t->x();
  out.v = s->deriv(DerivVec::kVelocity);
  return out;
}

void restore(BaseMechanicalState* s, const Saved& saved) {
  if (auto* t = dynamic_cast<Vec3State*>(s)) t->x() = saved.x3;
  if (auto* t = dynamic_cast<Rigid3State*>(s)) t->x() = saved.x6;
  s->deriv(DerivVec::kVelocity) = saved.v;
}

double relative(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const double scale = std::max({a.norm(), b.norm(), 1e-300});
  return (a - b).norm() / scale;
}

double relativeScalar(double a, double b) {
  return std::abs(a - b) / std::max({std::abs(a), std::abs(b), 1e-300});
}

/// Several states laid end to end in one flat vector of DoFs.
class StackedStates {
 public:
  explicit StackedStates(std::vector<BaseMechanicalState*> states) : states_(std::move(states)) {
    for (auto* s : states_) {
      offsets_[s] = size_;
      size_ += s->numDofs();
    }
  }
  Index size() const { return size_; }
  const std::vector<BaseMechanicalState*>& states() const { return states_; }
  const std::unordered_map<const BaseMechanicalState*, Index>& offsets() const { return offsets_; }

  Eigen::VectorXd get(DerivVec id) const {
    Eigen::VectorXd out(size_);
    for (auto* s : states_) out.segment(offsets_.at(s), s->numDofs()) = s->deriv(id);
    return out;
  }
  void set(DerivVec id, const Eigen::VectorXd& value) const {
    for (auto* s : states_) s->deriv(id) = value.segment(offsets_.at(s), s->numDofs());
  }
  void clear(DerivVec id) const {
    for (auto* s : states_) s->clear(id);
  }
  /// x ← x ⊕ factor·d.
  void move(const Eigen::VectorXd& d, double factor) const {
    for (auto* s : states_) s->addToPosition(d.segment(offsets_.at(s), s->numDofs()), factor);
  }
  std::vector<Saved> save() const {
    std::vector<Saved> out;
    for (auto* s : states_) out.push_back(testing::save(s));
    return out;
  }
  void restore(const std::vector<Saved>& saved) const {
    for (std::size_t i = 0; i < states_.size(); ++i) testing::restore(states_[i], saved[i]);
  }

 private:
  std::vector<BaseMechanicalState*> states_;
  std::unordered_map<const BaseMechanicalState*, Index> offsets_;
  Index size_ = 0;
};

Eigen::VectorXd randomUnit(Index n, std::mt19937& rng) {
  std::normal_distribution<double> normal;
  Eigen::VectorXd d(n);
  for (Index i = 0; i < n; ++i) d[i] = normal(rng);
  return d.normalized();
}

}  // namespace

DerivativeReport checkDerivatives(BaseForceField& ff, unsigned seed, double epsilon,
                                  bool check_energy) {
  const StackedStates stack(ff.states());
  const Index n = stack.size();
  const std::vector<Saved> saved = stack.save();
  stack.clear(DerivVec::kVelocity);
  std::mt19937 rng(seed);
  const Eigen::VectorXd d = randomUnit(n, rng);

  auto force = [&]() {
    stack.clear(DerivVec::kForce);
    ff.addForce();
    return stack.get(DerivVec::kForce);
  };
  // (kFactor K + bFactor B) d, by the product and by the assembled matrix.
  auto product = [&](double k_factor, double b_factor) {
    stack.set(DerivVec::kDx, d);
    stack.clear(DerivVec::kDf);
    ff.addDForce(k_factor, b_factor);
    return stack.get(DerivVec::kDf);
  };
  auto matrix = [&](double k_factor, double b_factor) {
    TripletAccumulator accumulator(stack.offsets());
    ff.addToMatrix(accumulator, k_factor, b_factor);
    Eigen::SparseMatrix<double> m;
    accumulator.build(m, n);
    return m;
  };

  DerivativeReport report;
  const Eigen::VectorXd f0 = force();
  report.force_norm = f0.norm();

  const Eigen::VectorXd kd = product(1.0, 0.0);
  const Eigen::SparseMatrix<double> k = matrix(1.0, 0.0);
  report.matrix_vs_product = relative(k * d, kd);
  const Eigen::SparseMatrix<double> kt = k.transpose();
  report.matrix_asymmetry = (k - kt).norm() / std::max(k.norm(), 1e-300);

  // Central differences in x, at zero velocity.
  stack.move(d, epsilon);
  const Eigen::VectorXd f_plus = force();
  const double e_plus = ff.potentialEnergy();
  stack.restore(saved);
  stack.clear(DerivVec::kVelocity);
  stack.move(d, -epsilon);
  const Eigen::VectorXd f_minus = force();
  const double e_minus = ff.potentialEnergy();
  stack.restore(saved);
  stack.clear(DerivVec::kVelocity);
  report.product_vs_fd = relative((f_plus - f_minus) / (2 * epsilon), kd);
  if (check_energy) {
    const double de = -(e_plus - e_minus) / (2 * epsilon);
    report.force_vs_energy = relativeScalar(de, f0.dot(d));
  }

  // Central differences in v, at the positions (caches recomputed there first).
  force();
  const Eigen::VectorXd v = randomUnit(n, rng);
  const Eigen::VectorXd bd = product(0.0, 1.0);
  report.damping_norm = bd.norm();
  report.damping_matrix_vs_product = relative(matrix(0.0, 1.0) * d, bd);
  stack.set(DerivVec::kVelocity, v + epsilon * d);
  const Eigen::VectorXd fv_plus = force();
  stack.set(DerivVec::kVelocity, v - epsilon * d);
  const Eigen::VectorXd fv_minus = force();
  report.damping_vs_fd = relative((fv_plus - fv_minus) / (2 * epsilon), bd);

  // Back to the state as given, the force field's caches (rotations, lengths) evaluated there.
  stack.restore(saved);
  force();
  stack.clear(DerivVec::kForce);
  stack.clear(DerivVec::kDf);
  return report;
}

MassReport checkMass(BaseMass& mass, unsigned seed) {
  BaseMechanicalState* state = mass.state();
  const StackedStates stack({state});
  const Index n = stack.size();
  const int dim = state->derivDim();
  const std::vector<Saved> saved = stack.save();
  std::mt19937 rng(seed);
  const Eigen::VectorXd d = randomUnit(n, rng);
  MassReport report;

  stack.set(DerivVec::kDx, d);
  stack.clear(DerivVec::kDf);
  mass.addMDx(1.0);
  const Eigen::VectorXd md = stack.get(DerivVec::kDf);
  TripletAccumulator accumulator(stack.offsets());
  mass.addToMatrix(accumulator, 1.0);
  Eigen::SparseMatrix<double> m;
  accumulator.build(m, n);
  report.matrix_vs_product = relative(m * d, md);
  const Eigen::SparseMatrix<double> mt = m.transpose();
  report.matrix_asymmetry = (m - mt).norm() / std::max(m.norm(), 1e-300);
  const Eigen::MatrixXd dense = Eigen::MatrixXd(m);
  report.smallest_eigenvalue = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(
                                   0.5 * (dense + dense.transpose()), Eigen::EigenvaluesOnly)
                                   .eigenvalues()
                                   .minCoeff();

  const Eigen::VectorXd v = randomUnit(n, rng);
  stack.set(DerivVec::kVelocity, v);
  report.kinetic_vs_matrix = relativeScalar(mass.kineticEnergy(), 0.5 * v.dot(m * v));

  const Vec3 g(0.3, -9.81, 1.7);  // m/s², off every axis
  Eigen::VectorXd gravity = Eigen::VectorXd::Zero(n), ex = Eigen::VectorXd::Zero(n);
  for (Index node = 0; node < state->size(); ++node) {
    gravity.segment<3>(dim * node) = g;
    ex[dim * node] = 1;
  }
  stack.clear(DerivVec::kForce);
  mass.addGravityForce(g);
  report.gravity_vs_matrix = relative(stack.get(DerivVec::kForce), m * gravity);
  report.total_mass = mass.totalMass();
  report.total_vs_matrix = relativeScalar(report.total_mass, ex.dot(m * ex));

  stack.restore(saved);
  stack.clear(DerivVec::kForce);
  stack.clear(DerivVec::kDf);
  return report;
}

MappingReport checkMapping(BaseMapping& mapping, unsigned seed, double epsilon) {
  auto* out = dynamic_cast<Vec3State*>(mapping.output());
  HAYSTACK_ASSERT(out != nullptr, "checkMapping: the mapping's output is a Vec3d state");
  const StackedStates in({mapping.input()});
  const StackedStates output({out});
  const Index n = in.size();
  const std::vector<Saved> saved = in.save();
  std::mt19937 rng(seed);
  const Eigen::VectorXd d = randomUnit(n, rng);
  const Eigen::VectorXd w = randomUnit(output.size(), rng);
  MappingReport report;

  mapping.apply();
  in.set(DerivVec::kDx, d);
  mapping.applyJ();
  const Eigen::VectorXd jd = output.get(DerivVec::kDx);
  report.jd_norm = jd.norm();
  Eigen::SparseMatrix<double> j;
  mapping.getJ(j);
  report.matrix_vs_product = relative(j * d, jd);
  const Eigen::SparseMatrix<double> jt = j.transpose();
  for (DerivVec id : {DerivVec::kForce, DerivVec::kDf}) {
    in.clear(id);
    output.set(id, w);
    mapping.applyJT(id);
    const Eigen::VectorXd jtw = in.get(id);
    report.transpose_vs_matrix = std::max(report.transpose_vs_matrix, relative(jt * w, jtw));
    report.adjoint = std::max(
        report.adjoint, std::abs(jd.dot(w) - d.dot(jtw)) / std::max(jd.norm() * w.norm(), 1e-300));
  }

  // The mapped velocity of a random input velocity.
  const Eigen::VectorXd v = randomUnit(n, rng);
  in.set(DerivVec::kVelocity, v);
  mapping.apply();
  report.velocity_vs_product = relative(output.get(DerivVec::kVelocity), j * v);

  auto positions = [&](double factor) {
    in.restore(saved);
    in.move(d, factor);
    mapping.apply();
    Eigen::VectorXd x(output.size());
    for (Index i = 0; i < out->size(); ++i) x.segment<3>(3 * i) = out->x()[i];
    return x;
  };
  const Eigen::VectorXd fd = (positions(epsilon) - positions(-epsilon)) / (2 * epsilon);
  report.product_vs_fd = relative(fd, jd);

  in.restore(saved);
  mapping.apply();
  in.clear(DerivVec::kForce);
  in.clear(DerivVec::kDf);
  output.clear(DerivVec::kForce);
  output.clear(DerivVec::kDf);
  return report;
}

void expectMappingDerivatives(BaseMapping& mapping, double fd_tolerance) {
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const MappingReport r = checkMapping(mapping, seed, 1e-6);
    EXPECT_GT(r.jd_norm, 0.1) << mapping.path() << " seed " << seed;
    EXPECT_LT(r.product_vs_fd, fd_tolerance) << mapping.path() << " seed " << seed;
    EXPECT_LT(r.matrix_vs_product, 1e-14);
    EXPECT_LT(r.transpose_vs_matrix, 1e-14);
    EXPECT_LT(r.adjoint, 1e-14);
    EXPECT_LT(r.velocity_vs_product, 1e-14);
  }
}

double ConstraintReport::worst(const std::vector<Index>& rows_checked) const {
  double out = 0;
  if (rows_checked.empty()) return error.size() ? error.maxCoeff() : 0.0;
  for (Index r : rows_checked) out = std::max(out, error[r]);
  return out;
}

ConstraintReport checkConstraint(BaseConstraint& constraint,
                                 const ConstraintCheckOptions& options) {
  ConstraintSet set;
  constraint.buildConstraints(set);
  ConstraintReport report;
  report.rows = set.numRows();
  report.violations = set.violations();
  report.error = Eigen::VectorXd::Zero(report.rows);
  const StackedStates stack(set.states());
  const Index n = stack.size();
  const std::vector<Saved> saved = stack.save();

  // H over the stacked DoFs.
  Eigen::SparseMatrix<double> h(report.rows, n);
  {
    std::vector<Eigen::Triplet<double>> entries;
    for (auto* s : stack.states()) {
      const ConstraintJacobian hs = set.jacobian(s);
      const Index offset = stack.offsets().at(s);
      for (Index r = 0; r < hs.outerSize(); ++r)
        for (ConstraintJacobian::InnerIterator it(hs, r); it; ++it)
          entries.emplace_back(r, offset + it.col(), it.value());
    }
    h.setFromTriplets(entries.begin(), entries.end());
  }
  report.jacobian_norm = h.norm();

  // Which DoFs may move.
  Eigen::VectorXd allowed = Eigen::VectorXd::Ones(n);
  if (options.translations_only)
    for (auto* s : stack.states())
      if (s->derivDim() == 6)
        for (Index dof = 0; dof < s->numDofs(); ++dof)
          if (dof % 6 >= 3) allowed[stack.offsets().at(s) + dof] = 0;
  std::vector<Eigen::VectorXd> directions;
  if (options.each_touched_dof) {
    const Eigen::SparseMatrix<double> hc = h;  // column-major: a column per DoF
    for (Index dof = 0; dof < n; ++dof) {
      if (allowed[dof] == 0 || hc.col(dof).nonZeros() == 0) continue;
      directions.push_back(Eigen::VectorXd::Unit(n, dof));
    }
  } else {
    std::mt19937 rng(options.seed);
    directions.push_back(randomUnit(n, rng).cwiseProduct(allowed).normalized());
  }
  report.directions = static_cast<Index>(directions.size());

  auto sameBlocks = [&](const ConstraintSet& other) {
    if (other.numRows() != set.numRows() || other.blockRows() != set.blockRows()) return false;
    for (std::size_t b = 0; b < set.blocks().size(); ++b)
      if (other.blocks()[b]->size() != set.blocks()[b]->size()) return false;
    return true;
  };
  for (const Eigen::VectorXd& dir : directions) {
    Eigen::VectorXd violation[2];
    for (int side = 0; side < 2; ++side) {
      stack.restore(saved);
      stack.move(dir, side ? options.epsilon : -options.epsilon);
      ConstraintSet perturbed;
      constraint.buildConstraints(perturbed);
      if (!sameBlocks(perturbed)) {
        report.same_rows = false;
        violation[side] = Eigen::VectorXd::Zero(report.rows);
        continue;
      }
      violation[side] = perturbed.violations();
    }
    const Eigen::VectorXd fd = (violation[1] - violation[0]) / (2 * options.epsilon);
    report.error = report.error.cwiseMax((fd - h * dir).cwiseAbs());
  }
  stack.restore(saved);
  ConstraintSet at_state;  // the constraint's caches back at the state
  constraint.buildConstraints(at_state);
  return report;
}

std::string derivativeTestKey(const std::string& class_name, const std::string& template_name) {
  std::string key = class_name;
  if (!template_name.empty()) key += "_" + template_name;
  std::replace(key.begin(), key.end(), ',', '_');
  return key;
}

}  // namespace haystack::testing
