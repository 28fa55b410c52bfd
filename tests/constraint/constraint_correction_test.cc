// Compliance in constraint space: the direct solver's forward solves on all rows at once and the
// warped factor give J A⁻¹ Jᵀ as one solve per row does; the corrections' W and motion agree.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>
#include <sstream>

#include "framework/base_linear_solver.h"
#include "framework/base_mechanical_state.h"
#include "tests/fem_scenes.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

using testing::BoxMesh;

class ConstraintComplianceTest : public testing::DiagnosticsTest {
 protected:
  std::unique_ptr<Scene> beam(const testing::NodeContent& solvers) {
    return load(
        testing::saggingBeamScene(BoxMesh(8, 2, 2, 0.16, 0.04, 0.04), solvers, {{"lumping", true}}),
        "beam.scn");
  }
  /// A few sparse rows on random free and fixed DoFs (fixed seed).
  static Eigen::SparseMatrix<double, Eigen::RowMajor> randomRows(int rows, int n) {
    std::mt19937 random(7);
    std::uniform_int_distribution<int> dof(0, n - 1);
    std::uniform_real_distribution<double> value(-1, 1);
    std::vector<Eigen::Triplet<double>> entries;
    for (int r = 0; r < rows; ++r)
      for (int k = 0; k < 6; ++k) entries.emplace_back(r, dof(random), value(random));
    Eigen::SparseMatrix<double, Eigen::RowMajor> j(rows, n);
    j.setFromTriplets(entries.begin(), entries.end());
    return j;
  }
};

TEST_F(ConstraintComplianceTest, ForwardSolvesOnAllRowsEqualOneSolvePerRow) {
  const std::pair<const char*, testing::NodeContent> cases[] = {
      {"direct", [](SceneNodeBuilder& node) { node.add("SparseLDLSolver", "solver"); }},
      {"warped PCG", [](SceneNodeBuilder& node) {
         node.add("PCGLinearSolver", "pcg")
             .set("update_step", 1000)
             .set("preconditioner", "@solver");
         node.add("WarpPreconditioner", "solver");
         node.add("SparseLDLSolver");
       }}};
  for (const auto& [solvers, content] : cases) {
    auto scene = beam(content);
    scene->step(5);  // the warp's rotations are not the identity any more
    auto* solver = dynamic_cast<BaseLinearSolver*>(scene->root().findComponent("/body/solver"));
    ASSERT_NE(solver, nullptr);
    auto* dofs = dynamic_cast<BaseMechanicalState*>(scene->root().findComponent("/body/dofs"));
    const auto j = randomRows(7, static_cast<int>(dofs->numDofs()));
    Eigen::MatrixXd fast = Eigen::MatrixXd::Zero(7, 7), reference = Eigen::MatrixXd::Zero(7, 7);
    ASSERT_TRUE(solver->addJMInvJt(j, 0.5, fast));
    ASSERT_TRUE(solver->BaseLinearSolver::addJMInvJt(j, 0.5, reference));
    EXPECT_LT((fast - reference).norm(), 1e-10 * reference.norm()) << solvers;
    EXPECT_LT((fast - fast.transpose()).norm(), 1e-12 * fast.norm()) << "W is symmetric";
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(fast);
    EXPECT_GT(eigen.eigenvalues().minCoeff(), 0) << "and positive definite";
  }
}

}  // namespace
}  // namespace haystack
