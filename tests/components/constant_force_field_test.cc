// ConstantForceField: through the derivative harness (no stiffness, no damping, the force minus
// the gradient of E = −Σ f·x) on Vec3d and Rigid3d states, and the force spread by totalForce.

#include <gtest/gtest.h>

#include "framework/base_force_field.h"
#include "tests/derivative_checks.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

class ConstantForceFieldTest : public testing::DiagnosticsTest {};

TEST_F(ConstantForceFieldTest, Derivatives_ConstantForceField_Vec3d) {
  auto scene = loadText(R"(<Node name="root" gravity="0 0 0">
  <MechanicalObject name="dofs" position="0 0 0  0.1 0 0  0 0.1 0  0 0 0.1"/>
  <ConstantForceField name="push" indices="1 3" forces="1 -2 0.5  0 3 1"/>
</Node>)");
  auto* push = dynamic_cast<BaseForceField*>(scene->root().findComponent("push"));
  ASSERT_NE(push, nullptr);
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const auto r = testing::checkDerivatives(*push, seed, 1e-6);
    EXPECT_GT(r.force_norm, 1.0);
    EXPECT_LT(r.force_vs_energy, 1e-9) << seed;
    EXPECT_EQ(r.product_vs_fd, 0) << "a constant force: no stiffness, exactly";
    EXPECT_EQ(r.matrix_vs_product, 0);
    EXPECT_EQ(r.damping_norm, 0);
    EXPECT_EQ(r.damping_vs_fd, 0);
  }
}

TEST_F(ConstantForceFieldTest, Derivatives_ConstantForceField_Rigid3d) {
  // A force and a torque on a turned frame. The torque has no potential here (E = −f·x only),
  // so the energy is checked with the force alone.
  for (const std::vector<double>& wrench :
       {std::vector<double>{1, -2, 0.5, 0, 0, 0}, std::vector<double>{1, -2, 0.5, 0.3, 0, -0.2}}) {
    SCOPED_TRACE(SceneValue(wrench).text());
    SceneGraphBuilder builder;
    builder.root().set("gravity", Vec3(0, 0, 0));
    builder.root()
        .add("MechanicalObject", "frame")
        .set("template", "Rigid3d")
        .set("position", std::vector<double>{0.1, 0.2, 0.3, 0, 0.3826834, 0, 0.9238795});
    builder.root().add("ConstantForceField", "push").set("force", wrench);  // N, then N·m
    auto scene = load(builder);
    auto* push = dynamic_cast<BaseForceField*>(scene->root().findComponent("push"));
    ASSERT_NE(push, nullptr);
    const bool torque = wrench[3] != 0 || wrench[4] != 0 || wrench[5] != 0;
    const auto r = testing::checkDerivatives(*push, 4, 1e-6, !torque);
    EXPECT_GT(r.force_norm, 1.0);
    if (!torque) {
      EXPECT_LT(r.force_vs_energy, 1e-9);
    }
    EXPECT_EQ(r.product_vs_fd, 0);
    EXPECT_EQ(r.damping_norm, 0);
  }
}

}  // namespace
}  // namespace haystack
