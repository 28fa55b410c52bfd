// PCG with a factorisation refreshed every few steps reaches the same answer as factorising at
// every step, in a few iterations.

#include <gtest/gtest.h>

#include <sstream>

#include "components/linearsolver/pcg_linear_solver.h"
#include "framework/base_mechanical_state.h"
#include "tests/fem_scenes.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

class PcgLinearSolverTest : public testing::DiagnosticsTest {
 protected:
  std::unique_ptr<Scene> sagging(const testing::NodeContent& solvers) {
    return load(testing::saggingBeamScene(testing::BoxMesh(12, 3, 3, 0.12, 0.03, 0.03), solvers),
                "sag.scn");
  }
  /// PCG "pcg" (100 iterations, relative tolerance 1e-9) preconditioned by the factor of
  /// SparseLDLSolver "ldl", refreshed every `update_step` solves; more PCG attributes in `extra`.
  static testing::NodeContent pcgOverLdl(int update_step, const SceneAttributes& extra = {}) {
    return [=](SceneNodeBuilder& node) {
      node.add("PCGLinearSolver", "pcg")
          .set({{"iterations", 100}, {"tolerance", 1e-9}, {"update_step", update_step}})
          .set(extra)
          .set("preconditioner", "@ldl");
      node.add("SparseLDLSolver", "ldl");
    };
  }
};

TEST_F(PcgLinearSolverTest, MatchesTheDirectSolverWithAnOccasionalFactorisation) {
  auto direct = sagging(testing::component("SparseLDLSolver"));
  auto pcg = sagging(pcgOverLdl(5));
  int max_iterations = 0;
  auto* solver = dynamic_cast<components::PCGLinearSolver*>(pcg->root().findComponent("/body/pcg"));
  ASSERT_NE(solver, nullptr);
  for (int step = 0; step < 30; ++step) {
    direct->step();
    pcg->step();
    max_iterations = std::max(max_iterations, solver->lastIterations());
    EXPECT_LE(solver->lastResidualRatio(), 1e-9);
  }
  EXPECT_EQ(solver->preconditionerRefreshes(), 6);
  // The beam falls fastest in its first steps, where the matrix changes most between refreshes.
  EXPECT_LT(max_iterations, 50) << "an old factor of a slowly changing matrix preconditions well";
  auto* a = dynamic_cast<Vec3State*>(direct->root().findComponent("/body/dofs"));
  auto* b = dynamic_cast<Vec3State*>(pcg->root().findComponent("/body/dofs"));
  double motion = 0, difference = 0;
  for (std::size_t i = 0; i < a->size(); ++i) {
    motion = std::max(motion, (a->x()[i] - a->x0()[i]).norm());
    difference = std::max(difference, (a->x()[i] - b->x()[i]).norm());
  }
  EXPECT_GT(motion, 0.005);
  EXPECT_LT(difference, 1e-6 * motion);
}

TEST_F(PcgLinearSolverTest, RefreshesAfterASolveThatTookTooManyIterations) {
  auto pcg = sagging(pcgOverLdl(1000, {{"refresh_iterations", 4}}));
  auto* solver = dynamic_cast<components::PCGLinearSolver*>(pcg->root().findComponent("/body/pcg"));
  ASSERT_NE(solver, nullptr);
  int expected_refreshes = 1;  // the first system
  bool refresh_next = false;
  for (int step = 0; step < 30; ++step) {
    pcg->step();
    if (step > 0 && refresh_next) ++expected_refreshes;
    EXPECT_EQ(solver->preconditionerRefreshes(), expected_refreshes) << "step " << step;
    // Right after a refresh the factor is exact: one iteration.
    if (step == 0 || refresh_next) {
      EXPECT_EQ(solver->lastIterations(), 1) << "step " << step;
    }
    refresh_next = solver->lastIterations() > 4;
  }
  EXPECT_GT(expected_refreshes, 2) << "the beam's fall makes the factor stale now and then";
  EXPECT_LT(expected_refreshes, 20) << "but not at every step";
}

TEST_F(PcgLinearSolverTest, ARightHandSideUnderTheAbsoluteToleranceCostsNoIteration) {
  auto pcg = sagging(pcgOverLdl(1000, {{"absoluteTolerance", 1e-12}}));
  auto* solver = dynamic_cast<components::PCGLinearSolver*>(pcg->root().findComponent("/body/pcg"));
  ASSERT_NE(solver, nullptr);
  pcg->step(3);  // the factor is of the first step's matrix: iterations are needed now
  auto* dofs = dynamic_cast<Vec3State*>(pcg->root().findComponent("/body/dofs"));
  const auto n = static_cast<long>(3 * dofs->size());
  Eigen::VectorXd x;
  const Eigen::VectorXd rounding = Eigen::VectorXd::Constant(n, 1e-17);  // |b| ≈ 2e-16
  ASSERT_TRUE(solver->solve(rounding, x));
  EXPECT_EQ(solver->lastIterations(), 0);
  EXPECT_EQ(x, Eigen::VectorXd::Zero(n));
  const Eigen::VectorXd load = Eigen::VectorXd::LinSpaced(n, -1e-3, 1e-3);
  ASSERT_TRUE(solver->solve(load, x));
  EXPECT_GE(solver->lastIterations(), 1);
  EXPECT_LE(solver->lastResidualRatio(), 1e-9) << "a real load: the relative tolerance decides";
}

TEST_F(PcgLinearSolverTest, SolvesColumnsSideBySideAsOneByOne) {
  // A stale factor (of the first step's matrix) and a corotational beam: several iterations,
  // a different number per column; a zero column costs none.
  auto pcg = sagging(pcgOverLdl(1000));
  auto* solver = dynamic_cast<components::PCGLinearSolver*>(pcg->root().findComponent("/body/pcg"));
  ASSERT_NE(solver, nullptr);
  pcg->step(5);
  auto* dofs = dynamic_cast<Vec3State*>(pcg->root().findComponent("/body/dofs"));
  const auto n = static_cast<long>(3 * dofs->size());
  Eigen::MatrixXd b(n, 4);
  b.col(0) = Eigen::VectorXd::LinSpaced(n, -1e-3, 1e-3);
  b.col(1) = Eigen::VectorXd::LinSpaced(n, 0, 1).array().sin() * 1e-3;
  b.col(2).setZero();
  b.col(3) = Eigen::VectorXd::LinSpaced(n, 0, 40).array().cos() * 1e-2;
  Eigen::MatrixXd together;
  ASSERT_TRUE(solver->solveColumns(b, together));
  const int most = solver->lastIterations();
  EXPECT_LE(solver->lastResidualRatio(), 1e-9);
  int slowest = 0;
  for (long c = 0; c < b.cols(); ++c) {
    Eigen::VectorXd alone;
    ASSERT_TRUE(solver->solve(b.col(c), alone));
    slowest = std::max(slowest, solver->lastIterations());
    // The same iterations; the blocked triangular solves round differently from one-column ones.
    EXPECT_LE((together.col(c) - alone).norm(), 1e-10 * std::max(alone.norm(), 1e-30))
        << "column " << c;
  }
  EXPECT_GE(slowest, 3) << "the stale factor needs iterations";
  EXPECT_EQ(most, slowest) << "the figures are the slowest column's";
  EXPECT_EQ(together.col(2), Eigen::VectorXd::Zero(n));
}

TEST_F(PcgLinearSolverTest, NeedsAPreconditionerOrSaysSo) {
  const std::string error = loadError(
      "<Node name=\"root\"><EulerImplicitSolver/>\n<PCGLinearSolver name=\"pcg\"/>"
      "<MechanicalObject position=\"0 0 0\"/></Node>");
  EXPECT_NE(error.find("bad.scn:2: error: PCGLinearSolver 'pcg': no preconditioner: link one "
                       "(preconditioner=\"@ldl\") or add a SparseLDLSolver to this node, or set "
                       "use_precond=\"0\""),
            std::string::npos)
      << error;
}

}  // namespace
}  // namespace haystack
