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

/// The harness at seeds 1..3 on springs away from rest with damping: forces above `min_force`
/// (N), K within `tolerance` of the finite differences, B exact (linear in the velocities).
void expectExactSpringDerivatives(BaseForceField& springs, double min_force, double tolerance) {
  for (unsigned seed = 1; seed <= 3; ++seed) {
    const auto r = testing::checkDerivatives(springs, seed, 1e-6);
    EXPECT_GT(r.force_norm, min_force);
    EXPECT_LT(r.product_vs_fd, tolerance) << seed;
    EXPECT_LT(r.matrix_vs_product, 1e-12);
    EXPECT_LT(r.force_vs_energy, tolerance);
    EXPECT_LT(r.matrix_asymmetry, 1e-14);
    EXPECT_GT(r.damping_norm, 1e-3);
    EXPECT_LT(r.damping_vs_fd, 1e-8);
    EXPECT_LT(r.damping_matrix_vs_product, 1e-12);
  }
}

TEST_F(SpringForceFieldTest, Derivatives_StiffSpringForceField_Vec3d) {
  // The jittered block is not at the springs' rest lengths only after it moves: step it so
  // springs are stretched, compressed and turned, then check at several states and directions.
  auto scene = load(testing::springBlockScene(4, testing::kDirectSolver.add, 0.05));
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
      // Damping 0.05 N·s/m along each spring: linear in the velocities.
      EXPECT_GT(r.damping_norm, 1e-3);
      EXPECT_LT(r.damping_vs_fd, 1e-8);
      EXPECT_LT(r.damping_matrix_vs_product, 1e-12);
    }
  }
}

TEST_F(SpringForceFieldTest, Derivatives_SpringForceField_Vec3d) {
  // Between two objects, stretched and turned, with damping.
  auto scene = loadText(R"(<Node name="root" gravity="0 0 0">
  <MechanicalObject name="a" position="0 0 0  0 0.3 0  0.1 0 0.2"/>
  <MechanicalObject name="b" position="0 0.5 0.1  0.2 0.1 0"/>
  <SpringForceField name="across" object1="@a" object2="@b" indices1="0 1 2" indices2="0 1 0"
                    stiffness="100 40 70" damping="0.5 0 2" lengths="0.4 0.1 0.3"/>
</Node>)");
  auto* across = dynamic_cast<BaseForceField*>(scene->root().findComponent("across"));
  ASSERT_NE(across, nullptr);
  expectExactSpringDerivatives(*across, 1.0, 1e-8);
}

TEST_F(SpringForceFieldTest, Derivatives_MeshSpringForceField_Vec3d) {
  // Edges, triangle edges and tetrahedron edges, each kind with its own stiffness and damping
  // per unit length, away from the rest shape.
  auto scene = loadText(R"(<Node name="root" gravity="0 0 0">
  <MeshTopology name="topology" position="0 0 0  0.1 0 0  0 0.1 0  0 0 0.1  0.2 0.1 0"
                lines="1 4" triangles="1 2 4" tetrahedra="0 1 2 3"/>
  <MechanicalObject name="dofs"/>
  <MeshSpringForceField name="springs" linesStiffness="20" linesDamping="0.1"
                        trianglesStiffness="30" trianglesDamping="0.2" tetrahedraStiffness="40"
                        tetrahedraDamping="0.3"/>
</Node>)");
  auto* dofs = dynamic_cast<Vec3State*>(scene->root().findComponent("dofs"));
  auto* springs = dynamic_cast<BaseForceField*>(scene->root().findComponent("springs"));
  ASSERT_NE(springs, nullptr);
  const Vec3 moved[5] = {
      {0.01, -0.02, 0.005}, {0.03, 0.01, 0}, {-0.004, 0.012, 0.02}, {0, 0, -0.03}, {0.02, 0, 0}};
  for (Index i = 0; i < 5; ++i) dofs->x()[i] += moved[i];
  expectExactSpringDerivatives(*springs, 0.1, 1e-7);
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
