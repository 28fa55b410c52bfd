// RestShapeSpringsForceField: force, energy and stiffness agree by finite differences; a node
// pushed by a constant force settles where the spring balances it (x − x0 = F / k), per point.

#include <gtest/gtest.h>

#include "framework/base_force_field.h"
#include "tests/derivative_checks.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

class RestShapeSpringsForceFieldTest : public testing::DiagnosticsTest {};

TEST_F(RestShapeSpringsForceFieldTest, Derivatives_RestShapeSpringsForceField_Vec3d) {
  auto scene = loadText(R"(<Node name="root" gravity="0 0 0">
  <MechanicalObject name="dofs" position="0 0 0  0.1 0 0  0 0.1 0  0 0 0.1"/>
  <RestShapeSpringsForceField name="anchor" points="0 2 3" stiffness="50 200 800"/>
</Node>)");
  auto* dofs = dynamic_cast<Vec3State*>(scene->root().findComponent("dofs"));
  auto* anchor = dynamic_cast<BaseForceField*>(scene->root().findComponent("anchor"));
  ASSERT_NE(dofs, nullptr);
  ASSERT_NE(anchor, nullptr);
  // Away from the rest shape, so that the forces are not zero.
  const Vec3 moved[4] = {{0.01, -0.02, 0.005}, {0.3, 0.1, 0}, {-0.004, 0.012, 0.02}, {0, 0, -0.03}};
  for (Index i = 0; i < 4; ++i) dofs->x()[i] += moved[i];
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const auto r = testing::checkDerivatives(*anchor, seed, 1e-6);
    EXPECT_GT(r.force_norm, 1.0) << "a state with real forces";
    EXPECT_LT(r.product_vs_fd, 1e-8);
    EXPECT_LT(r.matrix_vs_product, 1e-12);
    EXPECT_LT(r.force_vs_energy, 1e-8);
    EXPECT_LT(r.matrix_asymmetry, 1e-14);
    EXPECT_EQ(r.damping_norm, 0);
  }
  // The force of each point, and none on node 1 (not listed).
  dofs->clear(DerivVec::kForce);
  anchor->addForce();
  EXPECT_LT((dofs->f()[0] - (-50.0 * moved[0])).norm(), 1e-12);
  EXPECT_EQ(dofs->f()[1], Vec3::Zero());
  EXPECT_LT((dofs->f()[3] - (-800.0 * moved[3])).norm(), 1e-12);
  EXPECT_NEAR(anchor->potentialEnergy(),
              0.5 * (50 * moved[0].squaredNorm() + 200 * moved[2].squaredNorm() +
                     800 * moved[3].squaredNorm()),
              1e-15);
}

TEST_F(RestShapeSpringsForceFieldTest, APushedNodeSettlesWhereTheSpringBalancesTheForce) {
  // 2 N on each of two nodes held by 100 N/m and 400 N/m (one stiffness per point), and one
  // stiffness for all: F / k = 20 mm, 5 mm; 10 mm each.
  for (const std::vector<double>& stiffness : {std::vector<double>{100, 400}, {200}}) {
    SCOPED_TRACE(SceneValue(stiffness).text());
    SceneGraphBuilder builder;
    SceneNodeBuilder& root = builder.root();
    root.set("dt", 0.1).set("gravity", Vec3(0, 0, 0));
    root.add("EulerImplicitSolver").set("rayleighMass", 0.5).set("rayleighStiffness", 0);
    root.add("CGLinearSolver")
        .set("iterations", 50)
        .set("tolerance", 1e-30)
        .set("threshold", 1e-30);
    root.add("MechanicalObject", "dofs")
        .set("position", std::vector<Vec3>{{0, 0, 0}, {0.05, 0, 0}});
    root.add("UniformMass").set("totalMass", 0.02);
    root.add("ConstantForceField").set("force", Vec3(0, 0, 2));
    root.add("RestShapeSpringsForceField").set("stiffness", stiffness);
    auto scene = load(builder);
    auto* dofs = dynamic_cast<Vec3State*>(scene->root().findComponent("dofs"));
    ASSERT_NE(dofs, nullptr);
    scene->step(300);
    const bool per_point = stiffness.size() == 2;
    EXPECT_NEAR(dofs->x()[0].z(), per_point ? 0.02 : 0.01, 1e-10);
    EXPECT_NEAR(dofs->x()[1].z(), per_point ? 0.005 : 0.01, 1e-10);
    EXPECT_NEAR(dofs->x()[1].x(), 0.05, 1e-15) << "no force across the push";
  }
}

}  // namespace
}  // namespace haystack
