// Springs: force, energy and stiffness agree by finite differences in stretched, compressed and
// rotated states; the rest state gives no force; two-object springs work like one-object ones;
// MeshSpringForceField takes its stiffness and damping per unit length, as SOFA does.

#include <gtest/gtest.h>

#include "components/forcefield/spring_force_field.h"
#include "tests/derivative_checks.h"
#include "tests/spring_scenes.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

class SpringForceFieldTest : public testing::DiagnosticsTest {};

TEST_F(SpringForceFieldTest, DerivativesMatchFiniteDifferences) {
  // The jittered block is not at the springs' rest lengths only after it moves: step it so
  // springs are stretched, compressed and turned, then check at several states and directions.
  auto scene = loadText(testing::springBlockScene(4, testing::kDirectSolver, 0.05));
  auto* springs = dynamic_cast<BaseForceField*>(scene->root().findComponent("/Block/springs"));
  ASSERT_NE(springs, nullptr);
  for (int round = 0; round < 4; ++round) {
    scene->step(5);
    for (unsigned seed = 1; seed <= 3; ++seed) {
      const auto r = testing::checkDerivatives(*springs, 100 * round + seed, 1e-6);
      EXPECT_GT(r.force_norm, 1e-3) << "a state with real forces";
      EXPECT_LT(r.product_vs_fd, 1e-6) << "round " << round << " seed " << seed;
      EXPECT_LT(r.matrix_vs_product, 1e-12);
      EXPECT_LT(r.force_vs_energy, 1e-6);
      EXPECT_LT(r.matrix_asymmetry, 1e-14);
    }
  }
}

TEST_F(SpringForceFieldTest, NoForceAtRestAndTheRightForceWhenStretched) {
  auto scene = loadText(R"(<Node name="root" gravity="0 0 0">
  <MechanicalObject name="a" position="0 0 0  0 0.3 0"/>
  <MechanicalObject name="b" position="0 0.5 0"/>
  <StiffSpringForceField name="inside" object1="@a" object2="@a" spring="0 1 200 0 0.3"/>
  <StiffSpringForceField name="across" object1="@a" object2="@b" indices1="0" indices2="0"
                         stiffness="100" damping="0" lengths="0.4"/>
</Node>)");
  auto* a = dynamic_cast<Vec3State*>(scene->root().findComponent("a"));
  auto* b = dynamic_cast<Vec3State*>(scene->root().findComponent("b"));
  auto* inside = dynamic_cast<BaseForceField*>(scene->root().findComponent("inside"));
  auto* across = dynamic_cast<BaseForceField*>(scene->root().findComponent("across"));
  a->clear(DerivVec::kForce);
  b->clear(DerivVec::kForce);
  inside->addForce();
  EXPECT_EQ(a->f()[0], Vec3::Zero()) << "at its rest length";
  across->addForce();
  // Stretched by 0.1 m at 100 N/m: 10 N pulling a's node 0 up (towards b) and b's down.
  EXPECT_NEAR(a->f()[0].y(), 10.0, 1e-12);
  EXPECT_NEAR(b->f()[0].y(), -10.0, 1e-12);
  const auto r = testing::checkDerivatives(*across, 7, 1e-6);
  EXPECT_LT(r.product_vs_fd, 1e-6);
  EXPECT_LT(r.force_vs_energy, 1e-6);
  EXPECT_EQ(across->states().size(), 2u);
}

TEST_F(SpringForceFieldTest, MeshSpringsArePerUnitLengthAsInSofa) {
  // SOFA's MeshSpringForceField divides stiffness and damping by each edge's rest length: edges
  // of 0.1 m and 0.4 m, both stretched by 1 cm, pull with k/l·δ: 10 times and 2.5 times k·δ.
  auto scene = loadText(R"(<Node name="root" gravity="0 0 0">
  <MeshTopology name="topology" position="0 0 0  0.1 0 0  0.5 0 0" lines="0 1  1 2"/>
  <MechanicalObject name="dofs"/>
  <MeshSpringForceField name="springs" stiffness="20" damping="0"/>
</Node>)");
  auto* dofs = dynamic_cast<Vec3State*>(scene->root().findComponent("dofs"));
  auto* springs = dynamic_cast<BaseForceField*>(scene->root().findComponent("springs"));
  ASSERT_TRUE(dofs && springs);
  dofs->x()[0].x() = -0.01;  // the 0.1 m edge stretched by 1 cm
  dofs->x()[2].x() = 0.51;   // the 0.4 m edge stretched by 1 cm
  dofs->clear(DerivVec::kForce);
  springs->addForce();
  EXPECT_NEAR(dofs->f()[0].x(), 20.0 / 0.1 * 0.01, 1e-12);
  EXPECT_NEAR(dofs->f()[2].x(), -20.0 / 0.4 * 0.01, 1e-12);
  EXPECT_NEAR(dofs->f()[1].x(), -(dofs->f()[0].x() + dofs->f()[2].x()), 1e-12);
  const auto r = testing::checkDerivatives(*springs, 3, 1e-6);
  EXPECT_LT(r.product_vs_fd, 1e-6);
  EXPECT_LT(r.force_vs_energy, 1e-6);
}

TEST_F(SpringForceFieldTest, ChainOfUnequalMeshSpringsHangsWherePerLengthStiffnessSays) {
  // Five nodes hung from the first, edges of 0.1, 0.2, 0.1, 0.3 m, stiffness 40 N per unit
  // length, 0.05 kg a node: edge j carries the nodes below it, and stretches by W_j l_j / k.
  auto scene = loadText(R"(<Node name="root" dt="0.01" gravity="0 -9.81 0">
  <DefaultAnimationLoop/>
  <Node name="Chain">
    <EulerImplicitSolver rayleighMass="10" rayleighStiffness="0"/>
    <SparseLDLSolver/>
    <MeshTopology name="topology" position="0 0 0  0 -0.1 0  0 -0.3 0  0 -0.4 0  0 -0.7 0"
                  lines="0 1  1 2  2 3  3 4"/>
    <MechanicalObject name="dofs"/>
    <UniformMass vertexMass="0.05"/>
    <FixedConstraint indices="0"/>
    <MeshSpringForceField stiffness="40" damping="0"/>
  </Node>
</Node>)");
  scene->step(2000);
  const auto& x = dynamic_cast<Vec3State*>(scene->root().findComponent("/Chain/dofs"))->x();
  const double lengths[4] = {0.1, 0.2, 0.1, 0.3};
  double y = 0;
  for (int j = 0; j < 4; ++j) {
    const double carried = (4 - j) * 0.05 * 9.81;  // N: the nodes j+1..4
    y -= lengths[j] + carried * lengths[j] / 40.0;
    EXPECT_NEAR(x[static_cast<std::size_t>(j + 1)].y(), y, 1e-9) << "node " << j + 1;
  }
}

}  // namespace
}  // namespace haystack
