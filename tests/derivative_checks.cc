#include "tests/derivative_checks.h"

#include <random>
#include <unordered_map>

#include "framework/matrix_accumulator.h"

namespace haystack::testing {

namespace {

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

}  // namespace

DerivativeReport checkDerivatives(BaseForceField& ff, unsigned seed, double epsilon,
                                  bool check_energy) {
  const auto states = ff.states();
  std::unordered_map<const BaseMechanicalState*, Index> offsets;
  Index n = 0;
  for (auto* s : states) {
    offsets[s] = n;
    n += s->numDofs();
  }
  std::vector<Saved> saved;
  for (auto* s : states) {
    saved.push_back(save(s));
    s->clear(DerivVec::kVelocity);
  }
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  Eigen::VectorXd d(n);
  for (Index i = 0; i < n; ++i) d[i] = normal(rng);
  d.normalize();

  auto force = [&]() {
    Eigen::VectorXd f(n);
    for (auto* s : states) s->clear(DerivVec::kForce);
    ff.addForce();
    for (auto* s : states) f.segment(offsets[s], s->numDofs()) = s->deriv(DerivVec::kForce);
    return f;
  };
  auto move = [&](double factor) {
    for (auto* s : states) s->addToPosition(d.segment(offsets[s], s->numDofs()), factor);
  };

  DerivativeReport report;
  const Eigen::VectorXd f0 = force();
  report.force_norm = f0.norm();

  // K d through the product interface.
  for (auto* s : states) {
    s->deriv(DerivVec::kDx) = d.segment(offsets[s], s->numDofs());
    s->clear(DerivVec::kDf);
  }
  ff.addDForce(1.0, 0.0);
  Eigen::VectorXd kd(n);
  for (auto* s : states) kd.segment(offsets[s], s->numDofs()) = s->deriv(DerivVec::kDf);

  // K through the assembled matrix.
  TripletAccumulator accumulator(offsets);
  ff.addToMatrix(accumulator, 1.0, 0.0);
  Eigen::SparseMatrix<double> k;
  accumulator.build(k, n);
  const Eigen::VectorXd kd_matrix = k * d;
  report.matrix_vs_product = relative(kd_matrix, kd);
  const Eigen::SparseMatrix<double> kt = k.transpose();
  report.matrix_asymmetry = (k - kt).norm() / std::max(k.norm(), 1e-300);

  // Central differences.
  move(epsilon);
  const Eigen::VectorXd f_plus = force();
  const double e_plus = ff.potentialEnergy();
  for (std::size_t i = 0; i < states.size(); ++i) restore(states[i], saved[i]);
  for (auto* s : states) s->clear(DerivVec::kVelocity);
  move(-epsilon);
  const Eigen::VectorXd f_minus = force();
  const double e_minus = ff.potentialEnergy();
  for (std::size_t i = 0; i < states.size(); ++i) restore(states[i], saved[i]);

  report.product_vs_fd = relative((f_plus - f_minus) / (2 * epsilon), kd);
  if (check_energy) {
    const double de = -(e_plus - e_minus) / (2 * epsilon);
    const double fd = f0.dot(d);
    report.force_vs_energy = std::abs(de - fd) / std::max({std::abs(de), std::abs(fd), 1e-300});
  }
  for (auto* s : states) s->clear(DerivVec::kForce);
  return report;
}

}  // namespace haystack::testing
