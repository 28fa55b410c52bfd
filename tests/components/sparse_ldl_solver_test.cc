// The sparse direct solver factorises a linear body's constant system once and keeps the factor
// while the matrix stays the same bit for bit; a matrix that changes is factorised again.

#include <cholmod.h>
#include <gtest/gtest.h>

#include "components/linearsolver/sparse_ldl_solver.h"
#include "framework/base_mechanical_state.h"
#include "tests/fem_scenes.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

class SparseLdlSolverTest : public testing::DiagnosticsTest {
 protected:
  std::unique_ptr<Scene> sagging(const testing::NodeContent& solvers, const std::string& method) {
    return load(testing::saggingBeamScene(testing::BoxMesh(12, 3, 3, 0.12, 0.03, 0.03), solvers, {},
                                          {{"method", method}}),
                "sag.scn");
  }
  static testing::NodeContent ldl() {
    return [](SceneNodeBuilder& node) { node.add("SparseLDLSolver", "ldl"); };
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
  auto direct = sagging(ldl(), "small");
  auto cg = sagging(
      [](SceneNodeBuilder& node) {
        node.add("CGLinearSolver", "cg")
            .set({{"iterations", 2000}, {"tolerance", 1e-24}, {"threshold", 1e-30}});
      },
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
  auto direct = sagging(ldl(), "large");
  const int steps = 10;
  direct->step(steps);
  auto* ldl = dynamic_cast<components::SparseLDLSolver*>(direct->root().findComponent("/body/ldl"));
  ASSERT_NE(ldl, nullptr);
  // The first two steps start from rest (no rotation yet): the same matrix.
  EXPECT_GE(ldl->factorizationCount(), steps - 1);
  EXPECT_EQ(ldl->factorizationCount() + ldl->reuseCount(), steps);
}

TEST_F(SparseLdlSolverTest, SolvesColumnsAtOnceAsOneByOne) {
  auto direct = sagging(ldl(), "large");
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

TEST_F(SparseLdlSolverTest, ComplianceOfAFewRowsVisitsPartOfTheFactorAndAgrees) {
  // A block large enough for a supernodal factor; rows on a few nodes at one end, the other end
  // clamped.
  auto direct = load(testing::saggingBeamScene(testing::BoxMesh(24, 6, 6, 0.24, 0.06, 0.06), ldl()),
                     "block.scn");
  direct->step();
  auto* ldl = dynamic_cast<components::SparseLDLSolver*>(direct->root().findComponent("/body/ldl"));
  ASSERT_NE(ldl, nullptr);
  ASSERT_TRUE(ldl->supernodal()) << "the sparse path is the supernodal factor's";
  auto* dofs = dynamic_cast<Vec3State*>(direct->root().findComponent("/body/dofs"));
  const auto n = static_cast<int>(3 * dofs->size());
  // Rows as a needle patch makes them: a direction times weights on a few nodes near x = 0.24.
  std::vector<Eigen::Triplet<double>> entries;
  const int rows = 5;
  for (int r = 0; r < rows; ++r) {
    const Vec3 direction = Vec3(1.0 + r, 0.5 * r - 1, 0.3).normalized();
    for (int k = 0; k < 4; ++k) {
      const int node = static_cast<int>(dofs->size()) - 1 - 7 * k - r;
      for (int c = 0; c < 3; ++c)
        entries.emplace_back(r, 3 * node + c, (0.25 + 0.1 * k) * direction[c]);
    }
  }
  Eigen::SparseMatrix<double, Eigen::RowMajor> j(rows, n);
  j.setFromTriplets(entries.begin(), entries.end());
  Eigen::MatrixXd sparse = Eigen::MatrixXd::Zero(rows, rows);
  Eigen::MatrixXd reference = Eigen::MatrixXd::Zero(rows, rows);
  ASSERT_TRUE(ldl->addJMInvJt(j, 2.0, sparse));
  ASSERT_TRUE(ldl->BaseLinearSolver::addJMInvJt(j, 2.0, reference));  // a full solve per row
  EXPECT_LE((sparse - reference).norm(), 1e-12 * reference.norm());
  EXPECT_NE(ldl->lastSolveSummary().find("% of the factor"), std::string::npos);
  EXPECT_EQ(ldl->lastSolveSummary().find("on 100% of the factor"), std::string::npos)
      << "rows at one end reach part of the tree only: " << ldl->lastSolveSummary();
}

/// A 3D grid of nx × ny × nz nodes with 3 DoFs each, coupled as a tetrahedral mesh's stiffness
/// couples them (a dense 3×3 block between neighbours), made positive definite by its diagonal.
class GridSystem final : public LinearSystem {
 public:
  GridSystem(int nx, int ny, int nz) {
    const auto node = [ny, nz](int i, int j, int k) { return (i * ny + j) * nz + k; };
    std::vector<Eigen::Triplet<double>> entries;
    for (int i = 0; i < nx; ++i)
      for (int j = 0; j < ny; ++j)
        for (int k = 0; k < nz; ++k)
          for (int di = 0; di <= 1; ++di)
            for (int dj = -1; dj <= 1; ++dj)
              for (int dk = -1; dk <= 1; ++dk) {
                if (di == 0 && (dj < 0 || (dj == 0 && dk <= 0))) continue;  // each pair once
                const int a = i + di, b = j + dj, c = k + dk;
                if (a >= nx || b < 0 || b >= ny || c < 0 || c >= nz) continue;
                const int p = node(i, j, k), q = node(a, b, c);
                for (int r = 0; r < 3; ++r)
                  for (int s = 0; s < 3; ++s) {
                    const double v = r == s ? -1.0 : -0.1;
                    entries.emplace_back(3 * p + r, 3 * q + s, v);
                    entries.emplace_back(3 * q + s, 3 * p + r, v);
                    entries.emplace_back(3 * p + r, 3 * p + s, -v);  // diagonal dominance
                    entries.emplace_back(3 * q + s, 3 * q + r, -v);
                  }
              }
    const int rows = 3 * nx * ny * nz;
    for (int d = 0; d < rows; ++d) entries.emplace_back(d, d, 1.0);
    matrix_.resize(rows, rows);
    matrix_.setFromTriplets(entries.begin(), entries.end());
  }
  Index size() const override { return static_cast<Index>(matrix_.rows()); }
  void multiply(const Eigen::VectorXd& x, Eigen::VectorXd& y) const override { y = matrix_ * x; }
  void assemble(Eigen::SparseMatrix<double>& out) const override { out = matrix_; }
  /// CHOLMOD's analysis with the AMD ordering alone: nnz(L) and flops per entry of L.
  struct AmdAnalysis {
    double factor_nonzeros = -1;
    double flops_per_entry = -1;
  };
  AmdAnalysis amdAnalysis() const {
    Eigen::SparseMatrix<double> upper = matrix_.triangularView<Eigen::Upper>();
    upper.makeCompressed();
    cholmod_common c;
    cholmod_start(&c);
    c.print = 0;
    c.nmethods = 1;
    c.method[0].ordering = CHOLMOD_AMD;
    cholmod_sparse a{};
    a.nrow = a.ncol = static_cast<std::size_t>(upper.rows());
    a.nzmax = static_cast<std::size_t>(upper.nonZeros());
    a.p = upper.outerIndexPtr();
    a.i = upper.innerIndexPtr();
    a.x = upper.valuePtr();
    a.stype = 1;
    a.itype = CHOLMOD_INT;
    a.xtype = CHOLMOD_REAL;
    a.dtype = CHOLMOD_DOUBLE;
    a.sorted = a.packed = 1;
    AmdAnalysis out;
    if (cholmod_factor* l = cholmod_analyze(&a, &c)) {
      out = {c.lnz, c.fl / c.lnz};
      cholmod_free_factor(&l, &c);
    }
    cholmod_finish(&c);
    return out;
  }

 private:
  Eigen::SparseMatrix<double> matrix_;
};

TEST_F(SparseLdlSolverTest, OrdersWithMetisWhereItGivesTheSmallerFactor) {
  // On a 3D mesh nested dissection gives a smaller factor than minimum degree, but CHOLMOD's
  // default keeps AMD's unless its factor looks costly (≥ 500 flops per entry of L): the solver
  // tries both and keeps the smaller.
  auto scene = sagging(ldl(), "small");
  auto* ldl = dynamic_cast<components::SparseLDLSolver*>(scene->root().findComponent("/body/ldl"));
  ASSERT_NE(ldl, nullptr);
  // A slab four nodes thick, a layer as the abdominal wall is: AMD's factor has 2.6 M entries
  // (446 flops per entry), METIS's 1.9 M.
  const GridSystem grid(28, 28, 4);
  const GridSystem::AmdAnalysis amd_only = grid.amdAnalysis();
  const double amd = amd_only.factor_nonzeros;
  ASSERT_GT(amd, 0);
  ASSERT_LT(amd_only.flops_per_entry, 500) << "CHOLMOD's default would not have tried METIS";
  ldl->setSystem(grid);
  ASSERT_TRUE(ldl->hasFactor());
  EXPECT_LT(ldl->factorNonZeros(), 0.9 * amd);
  Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(grid.size(), -1, 2), x, ax;
  ASSERT_TRUE(ldl->solve(b, x));
  grid.multiply(x, ax);
  EXPECT_LE((ax - b).norm(), 1e-12 * b.norm());
}

}  // namespace
}  // namespace haystack
