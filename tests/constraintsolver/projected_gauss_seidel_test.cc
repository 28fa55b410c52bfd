// The constraint laws and the projected Gauss-Seidel solver against exact answers: enumerated
// active sets for the (box-)LCP rows, direct solves for bilateral rows, closed-form friction cases;
// the active-set refinement that finishes a solve exactly.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Dense>

#include "components/constraintsolver/active_set_refinement.h"
#include "components/constraintsolver/constraint_laws.h"
#include "components/constraintsolver/projected_gauss_seidel.h"

namespace haystack::components {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Tight enough that the forces (~10 N, W ~ 1e-3 m/N) are within 1e-8 N of the solution.
constexpr double kTightTolerance = 1e-15;
constexpr int kManyIterations = 100000;

/// Uniform numbers from a fixed seed; mt19937 is specified bit for bit, the mapping is ours.
class Random {
 public:
  explicit Random(std::uint32_t seed) : engine_(seed) {}
  double uniform(double lo, double hi) { return lo + (hi - lo) * (engine_() / 4294967296.0); }
  Eigen::VectorXd vector(Eigen::Index n, double lo, double hi) {
    Eigen::VectorXd v(n);
    for (Eigen::Index i = 0; i < n; ++i) v[i] = uniform(lo, hi);
    return v;
  }
  /// A symmetric positive definite compliance, entries ~1e-3 m/N, condition number ≲ 20.
  Eigen::MatrixXd compliance(Eigen::Index n) {
    Eigen::MatrixXd b(n, n);
    for (Eigen::Index i = 0; i < n; ++i) b.row(i) = vector(n, -1, 1).transpose();
    return 1e-3 *
           (b * b.transpose() / static_cast<double>(n) + 0.3 * Eigen::MatrixXd::Identity(n, n));
  }

 private:
  std::mt19937 engine_;
};

using Blocks = std::vector<std::unique_ptr<ConstraintResolution>>;

ConstraintProblem makeProblem(Eigen::MatrixXd w, Eigen::VectorXd d_free, Blocks blocks) {
  ConstraintProblem problem;
  problem.W = std::move(w);
  problem.d_free = std::move(d_free);
  problem.blocks = std::move(blocks);
  return problem;
}

/// Admissible interval of each row of a problem of one-row laws (bilateral: unbounded).
struct RowBounds {
  Eigen::VectorXd lower, upper;
};

/// The exact solution of the box LCP "d = d_free + W λ; per row, lower < λ < upper with d = 0, or
/// λ = lower with d ≥ 0, or λ = upper with d ≤ 0" by enumerating the 3ⁿ row states, one direct
/// solve each (W positive definite: the solution is unique).
std::optional<Eigen::VectorXd> enumerateBoxLcp(const Eigen::MatrixXd& w,
                                               const Eigen::VectorXd& d_free,
                                               const RowBounds& bounds) {
  const int n = static_cast<int>(d_free.size());
  int states = 1;
  for (int i = 0; i < n; ++i) states *= 3;
  for (int code = 0; code < states; ++code) {
    std::vector<int> state(n);  // 0: free, 1: at the lower bound, 2: at the upper bound
    bool possible = true;
    for (int i = 0, c = code; i < n; ++i, c /= 3) {
      state[i] = c % 3;
      if ((state[i] == 1 && !std::isfinite(bounds.lower[i])) ||
          (state[i] == 2 && !std::isfinite(bounds.upper[i])))
        possible = false;
    }
    if (!possible) continue;
    Eigen::VectorXd lambda = Eigen::VectorXd::Zero(n);
    std::vector<int> free;
    for (int i = 0; i < n; ++i) {
      if (state[i] == 0) free.push_back(i);
      if (state[i] == 1) lambda[i] = bounds.lower[i];
      if (state[i] == 2) lambda[i] = bounds.upper[i];
    }
    const Eigen::Index m = static_cast<Eigen::Index>(free.size());
    if (m > 0) {
      Eigen::MatrixXd w_ff(m, m);
      Eigen::VectorXd rhs(m);
      const Eigen::VectorXd fixed_part = d_free + w * lambda;
      for (Eigen::Index a = 0; a < m; ++a) {
        rhs[a] = -fixed_part[free[a]];
        for (Eigen::Index b = 0; b < m; ++b) w_ff(a, b) = w(free[a], free[b]);
      }
      const Eigen::VectorXd solved = w_ff.ldlt().solve(rhs);
      for (Eigen::Index a = 0; a < m; ++a) lambda[free[a]] = solved[a];
    }
    const Eigen::VectorXd d = d_free + w * lambda;
    const double eps = 1e-12;
    bool valid = true;
    for (int i = 0; i < n; ++i) {
      if (state[i] == 0)
        valid = valid && lambda[i] >= bounds.lower[i] - eps && lambda[i] <= bounds.upper[i] + eps;
      if (state[i] == 1) valid = valid && d[i] >= -eps;
      if (state[i] == 2) valid = valid && d[i] <= eps;
    }
    if (valid) return lambda;
  }
  return std::nullopt;
}

/// Solves from a cold start to kTightTolerance and expects convergence.
Eigen::VectorXd solve(const ConstraintProblem& problem, double sor = 1.0,
                      GaussSeidelResult* result_out = nullptr) {
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(problem.d_free.size());
  const GaussSeidelResult result =
      solveProjectedGaussSeidel(problem, lambda, kManyIterations, kTightTolerance, sor);
  EXPECT_TRUE(result.converged) << result.iterations << " iterations, residual " << result.residual;
  if (result_out) *result_out = result;
  return lambda;
}

TEST(ProjectedGaussSeidel, UnilateralMatchesEnumeratedLcp) {
  Random random(20240601);
  int active_rows = 0, rows = 0;
  for (int n = 1; n <= 6; ++n) {
    for (int trial = 0; trial < 20; ++trial) {
      Blocks blocks;
      for (int i = 0; i < n; ++i) blocks.push_back(std::make_unique<UnilateralResolution>());
      ConstraintProblem problem =
          makeProblem(random.compliance(n), random.vector(n, -0.01, 0.01), std::move(blocks));
      const std::optional<Eigen::VectorXd> exact =
          enumerateBoxLcp(problem.W, problem.d_free,
                          {Eigen::VectorXd::Zero(n), Eigen::VectorXd::Constant(n, kInfinity)});
      ASSERT_TRUE(exact.has_value());
      const Eigen::VectorXd lambda = solve(problem);
      EXPECT_LT((lambda - *exact).cwiseAbs().maxCoeff(), 1e-8) << "n = " << n;
      const Eigen::VectorXd d = computeViolations(problem, lambda);
      for (int i = 0; i < n; ++i) {
        EXPECT_GE(lambda[i], 0.0);
        EXPECT_GE(d[i], -1e-12);
        EXPECT_LT(std::abs(lambda[i] * d[i]), 1e-11);  // N·m
        active_rows += lambda[i] > 0;
      }
      EXPECT_LT(complementarityResidual(problem, lambda), 1e-12);
      rows += n;
    }
  }
  // Both kinds of rows are exercised: contacts that push and contacts that separate.
  EXPECT_GT(active_rows, rows / 4);
  EXPECT_LT(active_rows, 3 * rows / 4);
}

TEST(ProjectedGaussSeidel, BilateralEqualsDirectSolve) {
  Random random(7);
  for (int trial = 0; trial < 10; ++trial) {
    // Blocks of 1, 2 and 3 rows.
    Blocks blocks;
    blocks.push_back(std::make_unique<BilateralResolution>(2));
    blocks.push_back(std::make_unique<BilateralResolution>(1));
    blocks.push_back(std::make_unique<BilateralResolution>(3));
    ConstraintProblem problem =
        makeProblem(random.compliance(6), random.vector(6, -0.01, 0.01), std::move(blocks));
    const Eigen::VectorXd exact = problem.W.ldlt().solve(-problem.d_free);
    const Eigen::VectorXd lambda = solve(problem);
    EXPECT_LT((lambda - exact).cwiseAbs().maxCoeff(), 1e-8);
    EXPECT_LT(computeViolations(problem, lambda).cwiseAbs().maxCoeff(), 1e-12);
  }
  // One block over all rows is solved exactly by its first local solve; the second sweep
  // confirms it.
  Blocks one;
  one.push_back(std::make_unique<BilateralResolution>(6));
  ConstraintProblem problem =
      makeProblem(random.compliance(6), random.vector(6, -0.01, 0.01), std::move(one));
  GaussSeidelResult result;
  const Eigen::VectorXd lambda = solve(problem, 1.0, &result);
  EXPECT_EQ(result.iterations, 2);
  EXPECT_LT((lambda - problem.W.ldlt().solve(-problem.d_free)).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(ProjectedGaussSeidel, RedundantBilateralRowsShareTheForce) {
  // Rows 0 and 1 constrain the same motion (identical Jacobian rows): W is singular, and the
  // violations are consistent (equal on the two rows).
  Eigen::MatrixXd h(3, 4);
  h << 1, 0.5, 0, 0,  //
      1, 0.5, 0, 0,   //
      0, 1, 0, 2;
  const Eigen::MatrixXd w = 1e-3 * h * h.transpose();
  const Eigen::Vector3d d_free(-0.01, -0.01, 0.004);

  Blocks one;
  one.push_back(std::make_unique<BilateralResolution>(3));
  const auto* block = static_cast<const BilateralResolution*>(one.front().get());
  ConstraintProblem problem = makeProblem(w, d_free, std::move(one));
  const Eigen::VectorXd lambda = solve(problem);
  EXPECT_TRUE(block->rankDeficient());
  EXPECT_TRUE(lambda.allFinite());
  EXPECT_LT(computeViolations(problem, lambda).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(lambda[0], lambda[1], 1e-9);  // the least-norm split

  // The same rows as one-row blocks: Gauss-Seidel on a consistent singular system still
  // cancels every violation.
  Blocks rows;
  for (int i = 0; i < 3; ++i) rows.push_back(std::make_unique<BilateralResolution>(1));
  ConstraintProblem by_rows = makeProblem(w, d_free, std::move(rows));
  const Eigen::VectorXd lambda_rows = solve(by_rows);
  EXPECT_LT(computeViolations(by_rows, lambda_rows).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(lambda_rows[0] + lambda_rows[1], lambda[0] + lambda[1], 1e-8);

  // A regular block is not reported.
  Random random(3);
  Blocks regular;
  regular.push_back(std::make_unique<BilateralResolution>(3));
  const auto* regular_block = static_cast<const BilateralResolution*>(regular.front().get());
  ConstraintProblem spd = makeProblem(random.compliance(3), d_free, std::move(regular));
  solve(spd);
  EXPECT_FALSE(regular_block->rankDeficient());
}

TEST(ProjectedGaussSeidel, RowThatMovesNothingKeepsItsForce) {
  // Row 1 acts on fixed DoFs only (W_11 = 0): no force can change its violation, and the law
  // leaves its force at its projection instead of dividing by zero.
  Eigen::Matrix2d w;
  w << 2e-3, 0, 0, 0;
  Blocks blocks;
  blocks.push_back(std::make_unique<UnilateralResolution>());
  blocks.push_back(std::make_unique<UnilateralResolution>());
  ConstraintProblem problem = makeProblem(w, Eigen::Vector2d(-0.01, -0.005), std::move(blocks));
  const Eigen::VectorXd lambda = solve(problem);
  EXPECT_DOUBLE_EQ(lambda[0], 5.0);
  EXPECT_EQ(lambda[1], 0.0);
  EXPECT_DOUBLE_EQ(computeViolations(problem, lambda)[1], -0.005);
}

TEST(ProjectedGaussSeidel, MixedBilateralAndUnilateralMatchEnumeration) {
  Random random(11);
  for (int trial = 0; trial < 30; ++trial) {
    Blocks blocks;
    blocks.push_back(std::make_unique<BilateralResolution>(2));  // rows 0-1
    blocks.push_back(std::make_unique<UnilateralResolution>());  // row 2
    blocks.push_back(std::make_unique<UnilateralResolution>());  // row 3
    blocks.push_back(std::make_unique<BilateralResolution>(1));  // row 4
    blocks.push_back(std::make_unique<UnilateralResolution>());  // row 5
    ConstraintProblem problem =
        makeProblem(random.compliance(6), random.vector(6, -0.01, 0.01), std::move(blocks));
    RowBounds bounds{Eigen::VectorXd::Constant(6, -kInfinity),
                     Eigen::VectorXd::Constant(6, kInfinity)};
    for (int unilateral : {2, 3, 5}) bounds.lower[unilateral] = 0;
    const std::optional<Eigen::VectorXd> exact = enumerateBoxLcp(problem.W, problem.d_free, bounds);
    ASSERT_TRUE(exact.has_value());
    const Eigen::VectorXd lambda = solve(problem);
    EXPECT_LT((lambda - *exact).cwiseAbs().maxCoeff(), 1e-8);
    const Eigen::VectorXd d = computeViolations(problem, lambda);
    for (int bilateral : {0, 1, 4}) EXPECT_LT(std::abs(d[bilateral]), 1e-12);
    EXPECT_LT(complementarityResidual(problem, lambda), 1e-12);
  }
}

/// One row of compliance w (m/N) with free violation d_free (m) and the given law.
ConstraintProblem oneRow(double w, double d_free, std::unique_ptr<ConstraintResolution> law) {
  Blocks blocks;
  blocks.push_back(std::move(law));
  return makeProblem(Eigen::MatrixXd::Constant(1, 1, w), Eigen::VectorXd::Constant(1, d_free),
                     std::move(blocks));
}

TEST(ProjectedGaussSeidel, ThresholdSticksBelowAndSlipsAbove) {
  const double w = 2e-3;  // m/N; a violation of ∓4 mm needs ±2 N to cancel
  using Sides = ThresholdResolution::Sides;
  {  // below the threshold: bilateral
    const ConstraintProblem problem = oneRow(w, -0.004, std::make_unique<ThresholdResolution>(5));
    const Eigen::VectorXd lambda = solve(problem);
    EXPECT_DOUBLE_EQ(lambda[0], 2.0);
    EXPECT_NEAR(computeViolations(problem, lambda)[0], 0.0, 1e-15);
  }
  {  // above: the force saturates at +T and the negative violation remains (slip)
    const ConstraintProblem problem = oneRow(w, -0.004, std::make_unique<ThresholdResolution>(1.5));
    const Eigen::VectorXd lambda = solve(problem);
    EXPECT_EQ(lambda[0], 1.5);
    EXPECT_NEAR(computeViolations(problem, lambda)[0], -0.001, 1e-15);
  }
  {  // the other direction: −T, positive violation left
    const ConstraintProblem problem = oneRow(w, 0.004, std::make_unique<ThresholdResolution>(1.5));
    const Eigen::VectorXd lambda = solve(problem);
    EXPECT_EQ(lambda[0], -1.5);
    EXPECT_NEAR(computeViolations(problem, lambda)[0], 0.001, 1e-15);
  }
  {  // one-sided: no resistance the other way
    const ConstraintProblem positive =
        oneRow(w, 0.004, std::make_unique<ThresholdResolution>(1.5, Sides::kPositiveOnly));
    EXPECT_EQ(solve(positive)[0], 0.0);
    const ConstraintProblem negative =
        oneRow(w, -0.004, std::make_unique<ThresholdResolution>(1.5, Sides::kNegativeOnly));
    EXPECT_EQ(solve(negative)[0], 0.0);
    const ConstraintProblem resisted =
        oneRow(w, 0.004, std::make_unique<ThresholdResolution>(1.5, Sides::kNegativeOnly));
    EXPECT_EQ(solve(resisted)[0], -1.5);
  }
}

TEST(ProjectedGaussSeidel, MaximalForceCapsAUnilateralContact) {
  // A 10 mm penetration with W = 1e-3 m/N needs 10 N; the contact gives way at 4 N.
  const ConstraintProblem capped = oneRow(1e-3, -0.01, std::make_unique<UnilateralResolution>(4));
  const Eigen::VectorXd lambda = solve(capped);
  EXPECT_EQ(lambda[0], 4.0);
  EXPECT_NEAR(computeViolations(capped, lambda)[0], -0.006, 1e-15);  // still 6 mm in
  const ConstraintProblem holds = oneRow(1e-3, -0.01, std::make_unique<UnilateralResolution>(12));
  EXPECT_NEAR(solve(holds)[0], 10.0, 1e-12);
}

/// Five one-row laws with random thresholds (both sides, positive, negative), a capped contact
/// and a bilateral row; `bounds` gets their admissible intervals.
ConstraintProblem thresholdsAndCappedContact(Random& random, RowBounds& bounds) {
  using Sides = ThresholdResolution::Sides;
  const double t0 = random.uniform(0.5, 5), t1 = random.uniform(0.5, 5);
  const double t2 = random.uniform(0.5, 5), cap = random.uniform(0.5, 5);
  Blocks blocks;
  blocks.push_back(std::make_unique<ThresholdResolution>(t0));
  blocks.push_back(std::make_unique<ThresholdResolution>(t1, Sides::kPositiveOnly));
  blocks.push_back(std::make_unique<ThresholdResolution>(t2, Sides::kNegativeOnly));
  blocks.push_back(std::make_unique<UnilateralResolution>(cap));
  blocks.push_back(std::make_unique<BilateralResolution>(1));
  ConstraintProblem problem =
      makeProblem(random.compliance(5), random.vector(5, -0.01, 0.01), std::move(blocks));
  bounds = {Eigen::VectorXd(5), Eigen::VectorXd(5)};
  bounds.lower << -t0, 0, -t2, 0, -kInfinity;
  bounds.upper << t0, t1, 0, cap, kInfinity;
  return problem;
}

TEST(ProjectedGaussSeidel, ThresholdsAndCappedContactsMatchEnumeration) {
  Random random(5);
  for (int trial = 0; trial < 30; ++trial) {
    RowBounds bounds;
    const ConstraintProblem problem = thresholdsAndCappedContact(random, bounds);
    const std::optional<Eigen::VectorXd> exact = enumerateBoxLcp(problem.W, problem.d_free, bounds);
    ASSERT_TRUE(exact.has_value());
    const Eigen::VectorXd lambda = solve(problem);
    EXPECT_LT((lambda - *exact).cwiseAbs().maxCoeff(), 1e-8);
    EXPECT_LT(complementarityResidual(problem, lambda), 1e-12);
  }
}

TEST(ProjectedGaussSeidel, OneSidedThresholdIsACappedContact) {
  Random random(9);
  Blocks thresholds, contacts;
  for (int i = 0; i < 4; ++i) {
    thresholds.push_back(
        std::make_unique<ThresholdResolution>(3.0, ThresholdResolution::Sides::kPositiveOnly));
    contacts.push_back(std::make_unique<UnilateralResolution>(3.0));
  }
  const Eigen::MatrixXd w = random.compliance(4);
  const Eigen::VectorXd d_free = random.vector(4, -0.01, 0.01);
  const Eigen::VectorXd a = solve(makeProblem(w, d_free, std::move(thresholds)));
  const Eigen::VectorXd b = solve(makeProblem(w, d_free, std::move(contacts)));
  EXPECT_EQ(a, b);
}

/// A single frictional contact (rows: normal, tangent 1, tangent 2).
ConstraintProblem contact(const Eigen::Matrix3d& w, const Eigen::Vector3d& d_free, double mu) {
  Blocks blocks;
  blocks.push_back(std::make_unique<UnilateralWithFrictionResolution>(mu));
  return makeProblem(w, d_free, std::move(blocks));
}

/// Expects Coulomb's law at a sliding contact: on the cone's boundary, force opposite to the slip.
void expectSliding(const Eigen::Vector3d& lambda, const Eigen::Vector3d& d, double mu) {
  const Eigen::Vector2d force = lambda.tail<2>(), slip = d.tail<2>();
  EXPECT_GT(lambda[0], 0.0);
  EXPECT_NEAR(d[0], 0.0, 1e-12);
  EXPECT_NEAR(force.norm(), mu * lambda[0], 1e-12);
  EXPECT_GT(slip.norm(), 1e-6);
  EXPECT_LT((force + force.norm() * slip.normalized()).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(ProjectedGaussSeidel, FrictionSticksInsideTheCone) {
  // A coupled compliance and a demand whose sticking force (10, 1, −0.5) N lies inside the cone
  // of μ = 0.5 (|λ_t| = 1.12 < 5 N): the answer is the bilateral one, with no slip.
  Random random(13);
  const Eigen::Matrix3d w = random.compliance(3);
  const Eigen::Vector3d expected(10, 1, -0.5);
  const ConstraintProblem problem = contact(w, -w * expected, 0.5);
  const Eigen::VectorXd lambda = solve(problem);
  EXPECT_LT((lambda - expected).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT(computeViolations(problem, lambda).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(ProjectedGaussSeidel, FrictionSlidesOutsideTheCone) {
  // Isotropic tangential compliance: λ_n = 0.01 / 1e-3 = 10 N; sticking would need
  // −(0.03, −0.04) / 2e-3 = (−15, 20) N, |.| = 25 N > μ λ_n = 3 N, so the contact slides with
  // λ_t = 3 N against the slip direction (0.6, −0.8): (−1.8, 2.4) N, leaving a slip of
  // (0.03, −0.04) + 2e-3 (−1.8, 2.4) = (26.4, −35.2) mm.
  const Eigen::Matrix3d w = 1e-3 * Eigen::Vector3d(1, 2, 2).asDiagonal().toDenseMatrix();
  const ConstraintProblem problem = contact(w, Eigen::Vector3d(-0.01, 0.03, -0.04), 0.3);
  const Eigen::VectorXd lambda = solve(problem);
  EXPECT_LT((lambda - Eigen::Vector3d(10, -1.8, 2.4)).cwiseAbs().maxCoeff(), 1e-12);
  const Eigen::VectorXd d = computeViolations(problem, lambda);
  EXPECT_LT((d - Eigen::Vector3d(0, 0.0264, -0.0352)).cwiseAbs().maxCoeff(), 1e-15);
  expectSliding(lambda, d, 0.3);
}

TEST(ProjectedGaussSeidel, FrictionOpposesTheSlipForAnisotropicCompliance) {
  // Tangential compliance with unequal, coupled directions (normal uncoupled: λ_n = 10 N).
  Eigen::Matrix3d w;
  w << 1, 0, 0,   //
      0, 1, 0.5,  //
      0, 0.5, 4;
  w *= 1e-3;
  const Eigen::Vector3d d_free(-0.01, 0.03, -0.04);
  const double mu = 0.3;
  const ConstraintProblem problem = contact(w, d_free, mu);
  GaussSeidelResult result;
  const Eigen::VectorXd lambda = solve(problem, 1.0, &result);
  EXPECT_NEAR(lambda[0], 10.0, 1e-12);
  expectSliding(lambda, computeViolations(problem, lambda), mu);
  // The local solve is exact: the second sweep only confirms the first (a scalar tangential
  // step, as SOFA's, needs 10 sweeps here).
  EXPECT_EQ(result.iterations, 2);

  // The test can tell: scaling the sticking force radially onto the disc (what a block solve
  // followed by a radial projection converges to) leaves a slip at 0.18 rad from −λ_t.
  const Eigen::Matrix2d w_t = w.bottomRightCorner<2, 2>();
  const Eigen::Vector2d stick = -w_t.ldlt().solve(d_free.tail<2>());
  const Eigen::Vector2d radial = mu * 10 * stick.normalized();
  const Eigen::Vector2d slip = d_free.tail<2>() + w_t * radial;
  EXPECT_GT(std::acos(-radial.normalized().dot(slip.normalized())), 0.1);
}

TEST(ProjectedGaussSeidel, FrictionWithNormalTangentCoupling) {
  // A fully coupled compliance and a large tangential demand: still Coulomb at convergence.
  Random random(17);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Matrix3d w = random.compliance(3);
    const Eigen::Vector3d d_free(-0.01, random.uniform(-0.05, 0.05), random.uniform(-0.05, 0.05));
    const ConstraintProblem problem = contact(w, d_free, 0.2);
    const Eigen::VectorXd lambda = solve(problem);
    const Eigen::VectorXd d = computeViolations(problem, lambda);
    if (lambda.tail<2>().norm() < 0.2 * lambda[0] - 1e-9) {
      EXPECT_LT(d.cwiseAbs().maxCoeff(), 1e-12);  // sticking
    } else {
      expectSliding(lambda, d, 0.2);
    }
  }
}

TEST(ProjectedGaussSeidel, FrictionlessAndSeparatingContacts) {
  Random random(19);
  const Eigen::Matrix3d w = random.compliance(3);
  // μ = 0: no tangential force, and the normal force of the frictionless contact.
  const ConstraintProblem frictionless = contact(w, Eigen::Vector3d(-0.01, 0.02, 0.01), 0.0);
  const Eigen::VectorXd lambda = solve(frictionless);
  EXPECT_EQ(lambda[1], 0.0);
  EXPECT_EQ(lambda[2], 0.0);
  EXPECT_NEAR(lambda[0], 0.01 / w(0, 0), 1e-12);
  EXPECT_NEAR(lambda[0], solve(oneRow(w(0, 0), -0.01, std::make_unique<UnilateralResolution>()))[0],
              1e-12);
  // A positive gap: no force at all, whatever the tangential demand.
  const ConstraintProblem apart = contact(w, Eigen::Vector3d(0.01, 0.02, 0.01), 0.5);
  EXPECT_EQ(solve(apart), Eigen::Vector3d::Zero());
}

TEST(ProjectedGaussSeidel, FrictionalContactWithAMaximalForceGivesWay) {
  // The frictional contact of FrictionSlidesOutsideTheCone, whose normal force would be 10 N,
  // capped at 4 N: the normal saturates, the gap stays negative by 0.01 − 1e-3·4 = 6 mm, and the
  // friction disc shrinks to μ·4 N = 1.2 N against the slip.
  const Eigen::Matrix3d w = 1e-3 * Eigen::Vector3d(1, 2, 2).asDiagonal().toDenseMatrix();
  Blocks blocks;
  blocks.push_back(std::make_unique<UnilateralWithFrictionResolution>(0.3, 4.0));
  const ConstraintProblem problem =
      makeProblem(w, Eigen::Vector3d(-0.01, 0.03, -0.04), std::move(blocks));
  const Eigen::VectorXd lambda = solve(problem);
  EXPECT_LT((lambda - Eigen::Vector3d(4, -0.72, 0.96)).cwiseAbs().maxCoeff(), 1e-12);
  const Eigen::VectorXd d = computeViolations(problem, lambda);
  EXPECT_NEAR(d[0], -0.006, 1e-15);
  // Under the cap it is the uncapped contact.
  Blocks uncapped, capped;
  uncapped.push_back(std::make_unique<UnilateralWithFrictionResolution>(0.3));
  capped.push_back(std::make_unique<UnilateralWithFrictionResolution>(0.3, 10.5));
  EXPECT_EQ(solve(makeProblem(w, Eigen::Vector3d(-0.01, 0.03, -0.04), std::move(uncapped))),
            solve(makeProblem(w, Eigen::Vector3d(-0.01, 0.03, -0.04), std::move(capped))));
  // Projection: the normal onto [0, 4] N, then the tangent onto the disc of that normal.
  UnilateralWithFrictionResolution law(0.5, 4.0);
  Eigen::VectorXd f = Eigen::Vector3d(6, 3, 4);
  law.project(f);
  EXPECT_LT((f - Eigen::Vector3d(4, 1.2, 1.6)).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(ProjectedGaussSeidel, TwoFrictionalContactsOnOneBody) {
  // A rigid body (translational compliance c_t = 1e-3 m/N, rotational c_r = 2e-2 rad/(N m))
  // stands on two contacts at r = (±0.1, 0, −0.05) m from its centre, normal z, tangents x, y;
  // it is pressed 10 mm down and dragged 30 mm along y. The normal rows do not see the
  // tangential ones (r × z ⟂ r × y), and by symmetry each contact carries
  // λ_n = 10 mm / (2 c_t) = 5 N (W_n1n1 + W_n1n2 = 2 c_t). Sticking would need far more than
  // μ λ_n = 1 N, so each contact slides with λ_t = (0, −1) N; the drag also tilts the body about
  // x, so the slip left is 30 mm − 2 μ λ_n (c_t + c_r b²) = 30 − 2.1 = 27.9 mm at both contacts.
  const double c_t = 1e-3, c_r = 2e-2, mu = 0.2;
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(),
                        z = Eigen::Vector3d::UnitZ();
  Eigen::MatrixXd h(6, 6);  // rows: n, t1, t2 of each contact; columns: translation, rotation
  int row = 0;
  for (const Eigen::Vector3d& r :
       {Eigen::Vector3d(0.1, 0, -0.05), Eigen::Vector3d(-0.1, 0, -0.05)}) {
    for (const Eigen::Vector3d& direction : {z, x, y}) {
      h.row(row).head<3>() = direction.transpose();
      h.row(row++).tail<3>() = r.cross(direction).transpose();
    }
  }
  Eigen::VectorXd compliance(6);
  compliance << c_t, c_t, c_t, c_r, c_r, c_r;
  Eigen::VectorXd free_motion(6);  // translation (m), rotation (rad)
  free_motion << 0, 0.03, -0.01, 0, 0, 0;
  Blocks blocks;
  blocks.push_back(std::make_unique<UnilateralWithFrictionResolution>(mu));
  blocks.push_back(std::make_unique<UnilateralWithFrictionResolution>(mu));
  ConstraintProblem problem =
      makeProblem(h * compliance.asDiagonal() * h.transpose(), h * free_motion, std::move(blocks));
  ASSERT_GT(std::abs(problem.W(2, 5)), 1e-4);  // the contacts are coupled through the body
  const Eigen::VectorXd lambda = solve(problem);
  const Eigen::VectorXd d = computeViolations(problem, lambda);
  for (int k = 0; k < 2; ++k) {
    EXPECT_LT((lambda.segment<3>(3 * k) - Eigen::Vector3d(5, 0, -1)).cwiseAbs().maxCoeff(), 1e-9)
        << "contact " << k;
    EXPECT_LT((d.segment<3>(3 * k) - Eigen::Vector3d(0, 0, 0.0279)).cwiseAbs().maxCoeff(), 1e-12)
        << "contact " << k;
    expectSliding(lambda.segment<3>(3 * k), d.segment<3>(3 * k), mu);
  }
}

/// A problem with every kind of law: friction, bilateral, unilateral, threshold.
ConstraintProblem mixedProblem(Random& random) {
  Blocks blocks;
  blocks.push_back(std::make_unique<UnilateralWithFrictionResolution>(0.4));  // rows 0-2
  blocks.push_back(std::make_unique<BilateralResolution>(2));                 // rows 3-4
  blocks.push_back(std::make_unique<UnilateralResolution>());                 // row 5
  blocks.push_back(std::make_unique<ThresholdResolution>(2.0));               // row 6
  blocks.push_back(std::make_unique<UnilateralWithFrictionResolution>(0.1));  // rows 7-9
  Eigen::VectorXd d_free = random.vector(10, -0.01, 0.01);
  d_free[0] = d_free[7] = -0.01;  // both frictional contacts pressed
  return makeProblem(random.compliance(10), d_free, std::move(blocks));
}

TEST(ProjectedGaussSeidel, WarmStartIterationsAndMaximum) {
  Random random(23);
  const ConstraintProblem problem = mixedProblem(random);
  GaussSeidelResult cold;
  const Eigen::VectorXd solution = solve(problem, 1.0, &cold);
  EXPECT_GT(cold.iterations, 10);
  EXPECT_GE(cold.residual, 0.0);
  EXPECT_LT(cold.residual, kTightTolerance);
  EXPECT_LT(complementarityResidual(problem, solution), 1e-13);

  // From the solution: the first sweep changes (almost) nothing.
  Eigen::VectorXd lambda = solution;
  const GaussSeidelResult warm = solveProjectedGaussSeidel(problem, lambda, 1000, 1e-12);
  EXPECT_EQ(warm.iterations, 1);
  EXPECT_TRUE(warm.converged);
  EXPECT_LT(warm.residual, 1e-12);
  EXPECT_LT((lambda - solution).cwiseAbs().maxCoeff(), 1e-9);

  // An unreachable tolerance: exactly max_iterations sweeps, not converged, residual reported.
  lambda.setZero();
  const GaussSeidelResult capped = solveProjectedGaussSeidel(problem, lambda, 7, 0.0);
  EXPECT_EQ(capped.iterations, 7);
  EXPECT_FALSE(capped.converged);
  EXPECT_GT(capped.residual, 0.0);
  EXPECT_TRUE(std::isfinite(capped.residual));

  // No sweep at all: the warm start is only projected onto the admissible forces.
  lambda = Eigen::VectorXd::Constant(10, -1.0);
  const GaussSeidelResult none = solveProjectedGaussSeidel(problem, lambda, 0, 1e-6);
  EXPECT_EQ(none.iterations, 0);
  EXPECT_FALSE(none.converged);
  EXPECT_EQ(lambda[5], 0.0);                                 // unilateral: λ ≥ 0
  EXPECT_EQ(lambda.segment<3>(0), Eigen::Vector3d::Zero());  // friction: λ_n ≥ 0
  EXPECT_EQ(lambda[3], -1.0);                                // bilateral: free
  EXPECT_EQ(lambda[6], -1.0);                                // threshold: within ±2 N
}

TEST(ProjectedGaussSeidel, OverRelaxationGivesTheSameSolution) {
  Random random(29);
  for (int trial = 0; trial < 5; ++trial) {
    const ConstraintProblem problem = mixedProblem(random);
    const Eigen::VectorXd plain = solve(problem, 1.0);
    const Eigen::VectorXd relaxed = solve(problem, 1.2);
    EXPECT_LT((plain - relaxed).cwiseAbs().maxCoeff(), 1e-8);
    EXPECT_LT(complementarityResidual(problem, relaxed), 1e-12);
  }
}

TEST(ProjectedGaussSeidel, ComplementarityResidualMeasuresTheDeepestViolation) {
  // At λ = 0 a unilateral row's residual is its penetration, a separated row's is zero.
  Blocks blocks;
  for (int i = 0; i < 3; ++i) blocks.push_back(std::make_unique<UnilateralResolution>());
  Random random(31);
  const ConstraintProblem problem =
      makeProblem(random.compliance(3), Eigen::Vector3d(-0.002, 0.01, -0.007), std::move(blocks));
  EXPECT_DOUBLE_EQ(complementarityResidual(problem, Eigen::Vector3d::Zero()), 0.007);
  EXPECT_LT(complementarityResidual(problem, solve(problem)), 1e-13);
}

TEST(ActiveSetRefinement, FromAFewSweepsItMatchesEnumeration) {
  Random random(37);
  for (int trial = 0; trial < 30; ++trial) {
    RowBounds bounds;
    const ConstraintProblem problem = thresholdsAndCappedContact(random, bounds);
    const std::optional<Eigen::VectorXd> exact = enumerateBoxLcp(problem.W, problem.d_free, bounds);
    ASSERT_TRUE(exact.has_value());
    Eigen::VectorXd lambda = Eigen::VectorXd::Zero(5);
    solveProjectedGaussSeidel(problem, lambda, 2, 0.0);
    const ActiveSetResult refined = refineActiveSet(problem, lambda);
    EXPECT_TRUE(refined.exact) << "trial " << trial;
    EXPECT_EQ(refined.solved_rows, 5);
    EXPECT_LE(refined.iterations, 6);
    EXPECT_LT((lambda - *exact).cwiseAbs().maxCoeff(), 1e-9) << "trial " << trial;
  }
}

TEST(ActiveSetRefinement, NearlyRedundantRowsThatStallGaussSeidelAreSolvedExactly) {
  // 60 rows on 80 degrees of freedom, the blocks in pairs 1e-2 apart (two needle points in one
  // element of tissue): W = H Hᵀ is nearly singular and Gauss-Seidel crawls along its weak
  // directions. The free violations are those of a motion of the degrees of freedom (d_free = H u),
  // as a simulation's are.
  Random random(41);
  const Eigen::Index rows = 60, dofs = 80;
  Eigen::MatrixXd h(rows, dofs);
  for (Eigen::Index i = 0; i < rows; i += 6)  // blocks of 3 rows, each pair of blocks alike
    for (Eigen::Index r = 0; r < 3; ++r) {
      h.row(i + r) = random.vector(dofs, -1, 1).transpose();
      h.row(i + 3 + r) = h.row(i + r) + 1e-2 * random.vector(dofs, -1, 1).transpose();
    }
  h /= std::sqrt(static_cast<double>(dofs));
  const Eigen::MatrixXd w = 1e-3 * h * h.transpose();
  Blocks blocks;
  for (Eigen::Index i = 0; i < rows; i += 3) {
    blocks.push_back(std::make_unique<BilateralResolution>(2));
    blocks.push_back(std::make_unique<ThresholdResolution>(0.05));
  }
  const ConstraintProblem problem =
      makeProblem(w, 1e-3 * h * random.vector(dofs, -1, 1), std::move(blocks));
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(rows);
  const GaussSeidelResult sweeps = solveProjectedGaussSeidel(problem, lambda, 1000, 1e-10);
  EXPECT_FALSE(sweeps.converged) << "the case is meant to be hard for Gauss-Seidel";
  const double before = complementarityResidual(problem, lambda);
  const ActiveSetResult refined = refineActiveSet(problem, lambda);
  ASSERT_TRUE(refined.exact);
  const double after = complementarityResidual(problem, lambda);
  std::printf("  1000 sweeps: residual %.3g m; %d active-set iterations: %.3g m\n", before,
              refined.iterations, after);
  EXPECT_LT(after, 1e-12);
  EXPECT_LT(after, 1e-3 * before);
  // And Gauss-Seidel agrees: from the refined forces one sweep changes nothing.
  const GaussSeidelResult check = solveProjectedGaussSeidel(problem, lambda, 10, 1e-10);
  EXPECT_TRUE(check.converged);
  EXPECT_EQ(check.iterations, 1);
}

TEST(ActiveSetRefinement, CoulombContactsStickingOrSlidingAreSolvedExactly) {
  UnilateralWithFrictionResolution cone(0.5, 2.0);
  double mu = 0, max_normal = 0;
  EXPECT_TRUE(cone.coulombContact(mu, max_normal));
  EXPECT_EQ(mu, 0.5);
  EXPECT_EQ(max_normal, 2.0);
  EXPECT_FALSE(UnilateralResolution().coulombContact(mu, max_normal));

  // Random problems with two frictional contacts (μ from 0.05 to 2, one capped) among box rows:
  // from three sweeps the refinement alone, with no sweep after it, reaches the solution, whether
  // the contacts stick, slide or give way.
  Random random(43);
  int sliding = 0, sticking = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Eigen::Vector2d mus = random.vector(2, 0.05, 2.0);
    Blocks blocks;
    blocks.push_back(std::make_unique<UnilateralWithFrictionResolution>(mus[0]));        // 0-2
    blocks.push_back(std::make_unique<BilateralResolution>(2));                          // 3-4
    blocks.push_back(std::make_unique<UnilateralResolution>());                          // 5
    blocks.push_back(std::make_unique<ThresholdResolution>(2.0));                        // 6
    blocks.push_back(std::make_unique<UnilateralWithFrictionResolution>(mus[1], 15.0));  // 7-9
    Eigen::VectorXd d_free = random.vector(10, -0.01, 0.01);
    d_free[0] = d_free[7] = -0.01;  // both frictional contacts pressed
    const ConstraintProblem problem = makeProblem(random.compliance(10), d_free, std::move(blocks));
    const Eigen::VectorXd solution = solve(problem);
    Eigen::VectorXd lambda = Eigen::VectorXd::Zero(10);
    solveProjectedGaussSeidel(problem, lambda, 3, 0.0);
    const ActiveSetResult refined = refineActiveSet(problem, lambda);
    ASSERT_TRUE(refined.exact) << "trial " << trial;
    EXPECT_EQ(refined.solved_rows, 10);
    EXPECT_LE(refined.iterations, 10) << "trial " << trial;
    EXPECT_LT(complementarityResidual(problem, lambda), 1e-12) << "trial " << trial;
    EXPECT_LT((lambda - solution).cwiseAbs().maxCoeff(), 1e-8) << "trial " << trial;
    for (const Eigen::Index c : {Eigen::Index{0}, Eigen::Index{7}}) {
      const double mu_c = mus[c == 0 ? 0 : 1];
      if (solution[c] <= 0) continue;
      const bool on_cone = solution.segment<2>(c + 1).norm() > mu_c * solution[c] * (1 - 1e-9);
      (on_cone ? sliding : sticking)++;
    }
  }
  std::printf("  contacts at the solution: %d sliding, %d sticking\n", sliding, sticking);
  EXPECT_GE(sliding, 10) << "the case is meant to exercise sliding contacts";
  EXPECT_GE(sticking, 10) << "and sticking ones";
}

/// A constraint problem written out by the solver (tests/data/constraint/*.txt): a "blocks" line
/// (bilateral:SIZE, threshold:T, friction:MU:MAX), then "rows N", W row by row, "d_free ...",
/// "warm_start ...".
struct RecordedProblem {
  ConstraintProblem problem;
  Eigen::VectorXd warm_start;
};

RecordedProblem readRecordedProblem(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  RecordedProblem recorded;
  std::string line, word;
  Eigen::Index n = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    fields >> word;
    if (word == "blocks") {
      while (fields >> word) {
        std::vector<double> values;
        std::istringstream parts(word.substr(word.find(':') + 1));
        for (std::string part; std::getline(parts, part, ':');) values.push_back(std::stod(part));
        const std::string law = word.substr(0, word.find(':'));
        if (law == "bilateral")
          recorded.problem.blocks.push_back(
              std::make_unique<BilateralResolution>(static_cast<int>(values[0])));
        if (law == "threshold")
          recorded.problem.blocks.push_back(std::make_unique<ThresholdResolution>(values[0]));
        if (law == "friction")
          recorded.problem.blocks.push_back(
              std::make_unique<UnilateralWithFrictionResolution>(values[0], values[1]));
      }
    } else if (word == "rows") {
      fields >> n;
      recorded.problem.W.resize(n, n);
      for (Eigen::Index r = 0; r < n; ++r)
        for (Eigen::Index c = 0; c < n; ++c) in >> recorded.problem.W(r, c);
    } else if (word == "d_free" || word == "warm_start") {
      Eigen::VectorXd& v = word == "d_free" ? recorded.problem.d_free : recorded.warm_start;
      v.resize(n);
      for (Eigen::Index r = 0; r < n; ++r) fields >> v[r];
    }
  }
  return recorded;
}

TEST(ActiveSetRefinement, ATipContactSlidingAtTheEdgeOfItsConeConvergesInOneRound) {
  const RecordedProblem recorded = readRecordedProblem(std::string(HAYSTACK_TEST_DATA_DIR) +
                                                       "/constraint/ds10_capsule_contact.txt");
  const ConstraintProblem& problem = recorded.problem;
  ASSERT_EQ(problem.W.rows(), 15);
  ASSERT_EQ(problem.d_free.size(), 15);
  ASSERT_EQ(problem.blocks.size(), 9u);
  const double tolerance = 1e-8 * 15;  // the insertion scenes' tolerance, scaled by the rows

  Eigen::VectorXd sweeps_only = recorded.warm_start;
  const GaussSeidelResult plain = solveProjectedGaussSeidel(problem, sweeps_only, 1000, tolerance);
  EXPECT_FALSE(plain.converged) << "the case is meant to be hard for Gauss-Seidel";

  // GenericConstraintSolver's rounds: 20 sweeps, then the refinement, then sweeps again.
  Eigen::VectorXd lambda = recorded.warm_start;
  GaussSeidelResult first = solveProjectedGaussSeidel(problem, lambda, 20, tolerance);
  ASSERT_FALSE(first.converged);
  const ActiveSetResult refined = refineActiveSet(problem, lambda);
  ASSERT_TRUE(refined.exact);
  EXPECT_LT(complementarityResidual(problem, lambda), 1e-15);
  const GaussSeidelResult check = solveProjectedGaussSeidel(problem, lambda, 20, tolerance);
  EXPECT_TRUE(check.converged);
  EXPECT_EQ(check.iterations, 1);
  // The tip slides: its tangential force on the cone (μ = 1), its normal one below the puncture.
  const Eigen::Vector3d tip = lambda.tail<3>();
  EXPECT_GT(tip[0], 0.0);
  EXPECT_LT(tip[0], 0.5);
  EXPECT_NEAR(tip.tail<2>().norm(), tip[0], 1e-12);
  std::printf("  1000 sweeps: error %.3g m; 20 sweeps + %d active-set iterations: %.3g m\n",
              plain.residual, refined.iterations, complementarityResidual(problem, lambda));
}

}  // namespace
}  // namespace haystack::components
