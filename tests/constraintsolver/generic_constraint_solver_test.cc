// The GenericConstraintSolver component: its regularisation makes nearly redundant rows converge.

#include <gtest/gtest.h>

#include "components/constraintsolver/constraint_laws.h"
#include "components/constraintsolver/generic_constraint_solver.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

class GenericConstraintSolverTest : public testing::DiagnosticsTest {
 protected:
  /// Two bilateral rows that nearly repeat each other (two needle points in one tetrahedron).
  static void nearlyRedundant(ConstraintSet& set, Eigen::MatrixXd& w) {
    for (int r = 0; r < 2; ++r) {
      const Index row = set.addBlock(std::make_unique<components::BilateralResolution>(1));
      set.setViolation(row, -1e-3);
    }
    w.resize(2, 2);
    w << 1e-3, 1e-3 * (1 - 1e-6), 1e-3 * (1 - 1e-6), 1e-3;  // m/N
  }
};

TEST_F(GenericConstraintSolverTest, RegularizationLetsNearlyRedundantRowsConverge) {
  for (double epsilon : {0.0, 1e-4}) {
    SceneGraphBuilder xml;
    xml.root()
        .add("GenericConstraintSolver", "gs")
        .set({{"maxIterations", 500},
              {"tolerance", 1e-9},
              {"scaleTolerance", false},
              {"regularizationTerm", epsilon}});
    auto scene = load(xml);
    auto* gs =
        dynamic_cast<components::GenericConstraintSolver*>(scene->root().findComponent("gs"));
    ASSERT_NE(gs, nullptr);
    ConstraintSet set;
    Eigen::MatrixXd w;
    nearlyRedundant(set, w);
    Eigen::VectorXd lambda = Eigen::VectorXd::Zero(2);
    if (epsilon == 0) expectDiagnostic("Gauss-Seidel stopped unconverged after 500 sweeps");
    ASSERT_TRUE(gs->solveConstraints(w, set, lambda));
    const Eigen::VectorXd d = set.violations() + w * lambda;
    if (epsilon == 0) {
      EXPECT_FALSE(gs->lastResult().converged) << "500 sweeps are not enough";
    } else {
      EXPECT_TRUE(gs->lastResult().converged);
      EXPECT_LT(gs->lastResult().iterations, 100);
      // The rows hold up to the regularisation: |d| <= ε |λ| (each carries about 0.5 N).
      for (int r = 0; r < 2; ++r) EXPECT_LE(std::abs(d[r]), epsilon * std::abs(lambda[r]) + 1e-12);
      // The regularised answer: λ = d / (w + w' + ε) each, softer by ε.
      const double each = 1e-3 / (1e-3 + 1e-3 * (1 - 1e-6) + epsilon);
      EXPECT_NEAR(lambda[0], each, 1e-5);
      EXPECT_NEAR(lambda[1], each, 1e-5);
    }
  }
}

}  // namespace
}  // namespace haystack
