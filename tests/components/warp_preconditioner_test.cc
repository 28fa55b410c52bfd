// The warped preconditioner: node rotations from a corotational body, one factorisation that
// stays exact for a rigidly rotated body, and PCG answers equal to the direct solver's.

#include <gtest/gtest.h>

#include "components/forcefield/tetrahedron_fem_force_field.h"
#include "components/linearsolver/pcg_linear_solver.h"
#include "components/linearsolver/warp_preconditioner.h"
#include "framework/base_mechanical_state.h"
#include "tests/fem_scenes.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

using testing::BoxMesh;
using testing::NodeContent;

class WarpPreconditionerTest : public testing::DiagnosticsTest {
 protected:
  /// A beam clamped at x = 0 under gravity, with the given solvers and FEM method.
  std::unique_ptr<Scene> beam(const NodeContent& solvers, const std::string& method = "large") {
    return load(
        testing::saggingBeamScene(BoxMesh(12, 3, 3, 0.12, 0.03, 0.03), solvers, {{"lumping", true}},
                                  {{"name", "fem"}, {"method", method}}),
        "beam.scn");
  }
  static Vec3State& dofs(Scene& s) {
    return *dynamic_cast<Vec3State*>(s.root().findComponent("/body/dofs"));
  }
  static components::PCGLinearSolver& pcg(Scene& s) {
    return *dynamic_cast<components::PCGLinearSolver*>(s.root().findComponent("/body/pcg"));
  }
  /// PCG (200 iterations, relative tolerance `tolerance`) preconditioned by a factor of
  /// `preconditioner`
  /// ("warp": a WarpPreconditioner over it, "ldl": the factor itself), refreshed every
  /// `update_step` solves; more PCG attributes in `extra`.
  static NodeContent pcgOver(const std::string& preconditioner, int update_step,
                             const SceneAttributes& extra = {}, double tolerance = 1e-9) {
    return [=](SceneNodeBuilder& node) {
      node.add("PCGLinearSolver", "pcg")
          .set({{"iterations", 200},
                {"tolerance", tolerance},
                {"update_step", update_step},
                {"preconditioner", "@" + preconditioner}})
          .set(extra);
      if (preconditioner == "warp") node.add("WarpPreconditioner", "warp");
      node.add("SparseLDLSolver", "ldl");
    };
  }
  static NodeContent warped(int update_step) { return pcgOver("warp", update_step); }
};

TEST_F(WarpPreconditionerTest, NodeRotationsOfARigidlyRotatedBodyAreItsRotation) {
  const Mat3 rotation = Eigen::AngleAxisd(1.1, Vec3(1, 2, -0.5).normalized()).toRotationMatrix();
  for (const char* method : {"large", "polar", "svd"}) {
    auto scene = beam(testing::component("SparseLDLSolver"), method);
    for (auto& p : dofs(*scene).x()) p = rotation * p + Vec3(0.3, -0.2, 0.1);
    auto* fem = dynamic_cast<components::TetrahedronFEMForceField*>(
        scene->root().findComponent("/body/fem"));
    dofs(*scene).clear(DerivVec::kForce);
    fem->addForce();
    std::vector<Mat3> nodes;
    fem->nodeRotations(nodes);
    ASSERT_EQ(nodes.size(), dofs(*scene).size());
    double worst = 0;
    for (const auto& r : nodes) worst = std::max(worst, (r - rotation).norm());
    EXPECT_LT(worst, 1e-12) << method;
  }
}

TEST_F(WarpPreconditionerTest, OneFactorisationStaysExactWhenTheBodyTurnsRigidly) {
  // Factorised at rest; then the whole body (clamp included) is put back in its rest shape turned
  // by 90 degrees. The system
  // is exactly Q A Qᵀ, so the warped factor solves it in one iteration, the unwarped one does not.
  auto run = [&](const NodeContent& solvers) {
    auto scene = beam(solvers);
    scene->step();  // the factorisation, at rest
    const Mat3 q = Eigen::AngleAxisd(EIGEN_PI / 2, Vec3::UnitX()).toRotationMatrix();
    // Back to the rest shape, turned (K depends on positions only).
    auto& x = dofs(*scene).x();
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = q * dofs(*scene).x0()[i];
    scene->step();
    return std::make_pair(pcg(*scene).lastIterations(), pcg(*scene).lastResidualRatio());
  };
  const auto [warped_iterations, warped_ratio] = run(warped(1000));
  EXPECT_EQ(warped_iterations, 1);
  EXPECT_LE(warped_ratio, 1e-9);
  // The same factor unwarped: 200 iterations do not reach the tolerance.
  const auto [plain_iterations, plain_ratio] = run(pcgOver("ldl", 1000));
  EXPECT_EQ(plain_iterations, 200);
  EXPECT_GT(plain_ratio, 1e-6);
}

TEST_F(WarpPreconditionerTest, PcgWithAWarpedFactorMatchesTheDirectSolver) {
  for (int update_step : {1000, 5}) {
    auto direct = beam(testing::component("SparseLDLSolver"));
    auto iterative = beam(warped(update_step));
    auto* warp = dynamic_cast<components::WarpPreconditioner*>(
        iterative->root().findComponent("/body/warp"));
    ASSERT_NE(warp, nullptr);
    int max_iterations = 0;
    for (int step = 0; step < 30; ++step) {
      direct->step();
      iterative->step();
      EXPECT_LE(pcg(*iterative).lastResidualRatio(), 1e-9);
      max_iterations = std::max(max_iterations, pcg(*iterative).lastIterations());
    }
    EXPECT_EQ(warp->refactorizations(), update_step == 5 ? 6 : 1);
    EXPECT_LT(max_iterations, 40) << update_step;
    double motion = 0, difference = 0;
    for (std::size_t i = 0; i < dofs(*direct).size(); ++i) {
      motion = std::max(motion, (dofs(*direct).x()[i] - dofs(*direct).x0()[i]).norm());
      difference = std::max(difference, (dofs(*direct).x()[i] - dofs(*iterative).x()[i]).norm());
    }
    EXPECT_GT(motion, 0.005);
    EXPECT_LT(difference, 1e-6 * motion) << update_step;
  }
}

TEST_F(WarpPreconditionerTest, WarmStartGivesTheSameMotionInFewerIterations) {
  auto a = beam(pcgOver("ldl", 10, {}, 1e-8));
  auto b = beam(pcgOver("ldl", 10, {{"warmStart", true}}, 1e-8));
  int cold_total = 0, warm_total = 0;
  for (int step = 0; step < 20; ++step) {
    a->step();
    b->step();
    cold_total += pcg(*a).lastIterations();
    warm_total += pcg(*b).lastIterations();
    EXPECT_LE(pcg(*b).lastResidualRatio(), 1e-8);
  }
  EXPECT_LT(warm_total, cold_total);
  double motion = 0, difference = 0;
  for (std::size_t i = 0; i < dofs(*a).size(); ++i) {
    motion = std::max(motion, (dofs(*a).x()[i] - dofs(*a).x0()[i]).norm());
    difference = std::max(difference, (dofs(*a).x()[i] - dofs(*b).x()[i]).norm());
  }
  EXPECT_LT(difference, 1e-5 * motion);
  // reset() forgets the previous solution: a rerun is bit-identical to the first run.
  const std::vector<Vec3> first = dofs(*b).x();
  b->reset();
  b->step(20);
  for (std::size_t i = 0; i < first.size(); ++i) EXPECT_EQ(dofs(*b).x()[i], first[i]);
}

TEST_F(WarpPreconditionerTest, SaysWhatItLacks) {
  const std::string no_inner = loadError(
      "<Node name=\"root\"><EulerImplicitSolver/><PCGLinearSolver preconditioner=\"@warp\"/>\n"
      "<WarpPreconditioner name=\"warp\"/><MechanicalObject position=\"0 0 0\"/></Node>");
  EXPECT_NE(no_inner.find("bad.scn:2: error: WarpPreconditioner 'warp': no inner solver: put a "
                          "SparseLDLSolver after this component in the node or link one "
                          "(linearSolver=\"@ldl\")"),
            std::string::npos)
      << no_inner;
  const std::string no_finder = loadError(
      "<Node name=\"root\"><EulerImplicitSolver/><PCGLinearSolver preconditioner=\"@warp\"/>\n"
      "<WarpPreconditioner name=\"warp\"/><SparseLDLSolver/>"
      "<MechanicalObject position=\"0 0 0\"/></Node>");
  EXPECT_NE(no_finder.find("bad.scn:2: error: WarpPreconditioner 'warp': no rotation finder: add "
                           "a TetrahedronFEMForceField to this node or below, or link one "
                           "(rotationFinder=\"@fem\")"),
            std::string::npos)
      << no_finder;
  const std::string wrong_kind = loadError(
      "<Node name=\"root\"><EulerImplicitSolver/><PCGLinearSolver preconditioner=\"@warp\"/>\n"
      "<WarpPreconditioner name=\"warp\" rotationFinder=\"@ldl\"/><SparseLDLSolver name=\"ldl\"/>"
      "<MechanicalObject position=\"0 0 0\"/></Node>");
  EXPECT_NE(wrong_kind.find("rotationFinder"), std::string::npos) << wrong_kind;
}

}  // namespace
}  // namespace haystack
