// The sparse direct solver factorises a linear body's constant system once and keeps the factor
// while the matrix stays the same bit for bit; a matrix that changes is factorised again.

#include <gtest/gtest.h>

#include "components/linearsolver/sparse_ldl_solver.h"
#include "framework/base_mechanical_state.h"
#include "tests/fem_scenes.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

class SparseLdlSolverTest : public testing::DiagnosticsTest {
 protected:
  std::unique_ptr<Scene> sagging(const std::string& solvers, const std::string& method) {
    return loadText(testing::saggingBeamScene(testing::BoxMesh(12, 3, 3, 0.12, 0.03, 0.03), solvers,
                                              "", "method=\"" + method + "\""),
                    "sag.scn");
  }
  static double largestDifference(Scene& a, Scene& b, double* motion) {
    auto* x = dynamic_cast<Vec3State*>(a.root().findComponent("/body/dofs"));
    auto* y = dynamic_cast<Vec3State*>(b.root().findComponent("/body/dofs"));
    double difference = 0;
    *motion = 0;
    for (std::size_t i = 0; i < x->size(); ++i) {
      *motion = std::max(*motion, (x->x()[i] - x->x0()[i]).norm());
      difference = std::max(difference, (x->x()[i] - y->x()[i]).norm());
    }
    return difference;
  }
};

TEST_F(SparseLdlSolverTest, FactorisesALinearBodysConstantSystemOnce) {
  auto direct = sagging("<SparseLDLSolver name=\"ldl\"/>", "small");
  auto cg = sagging(
      "<CGLinearSolver name=\"cg\" iterations=\"2000\" tolerance=\"1e-24\" threshold=\"1e-30\"/>",
      "small");
  const int steps = 20;
  direct->step(steps);
  cg->step(steps);
  auto* ldl = dynamic_cast<components::SparseLDLSolver*>(direct->root().findComponent("/body/ldl"));
  ASSERT_NE(ldl, nullptr);
  EXPECT_EQ(ldl->factorizationCount(), 1);
  EXPECT_EQ(ldl->reuseCount(), steps - 1);
  double motion = 0;
  const double difference = largestDifference(*direct, *cg, &motion);
  EXPECT_GT(motion, 0.005) << "the beam sags";
  EXPECT_LT(difference, 1e-8 * motion) << "the kept factor solves the systems of every step";
}

TEST_F(SparseLdlSolverTest, FactorisesAgainWhenTheMatrixChanges) {
  // Corotational: the element rotations, and with them the matrix, change as the beam sags.
  auto direct = sagging("<SparseLDLSolver name=\"ldl\"/>", "large");
  const int steps = 10;
  direct->step(steps);
  auto* ldl = dynamic_cast<components::SparseLDLSolver*>(direct->root().findComponent("/body/ldl"));
  ASSERT_NE(ldl, nullptr);
  // The first two steps start from rest (no rotation yet): the same matrix.
  EXPECT_GE(ldl->factorizationCount(), steps - 1);
  EXPECT_EQ(ldl->factorizationCount() + ldl->reuseCount(), steps);
}

TEST_F(SparseLdlSolverTest, SolvesColumnsAtOnceAsOneByOne) {
  auto direct = sagging("<SparseLDLSolver name=\"ldl\"/>", "large");
  direct->step(3);
  auto* ldl = dynamic_cast<components::SparseLDLSolver*>(direct->root().findComponent("/body/ldl"));
  ASSERT_NE(ldl, nullptr);
  auto* dofs = dynamic_cast<Vec3State*>(direct->root().findComponent("/body/dofs"));
  const auto n = static_cast<long>(3 * dofs->size());
  Eigen::MatrixXd b(n, 3);
  b.col(0) = Eigen::VectorXd::LinSpaced(n, -1, 1);
  b.col(1) = Eigen::VectorXd::LinSpaced(n, 0, 30).array().sin();
  b.col(2) = Eigen::VectorXd::Unit(n, n / 2);
  Eigen::MatrixXd together;
  ASSERT_TRUE(ldl->solveColumns(b, together));
  ASSERT_EQ(together.cols(), 3);
  for (long c = 0; c < b.cols(); ++c) {
    Eigen::VectorXd alone;
    ASSERT_TRUE(ldl->solve(b.col(c), alone));
    EXPECT_LE((together.col(c) - alone).norm(), 1e-12 * alone.norm()) << "column " << c;
  }
}

}  // namespace
}  // namespace haystack
