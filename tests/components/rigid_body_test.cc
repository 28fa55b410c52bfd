// A Rigid3d frame with a UniformMass under gravity and a constant torque: backward Euler gives
// v_n = n h a exactly and x_n = a h² n (n + 1) / 2, for the translation and the rotation alike.

#include <gtest/gtest.h>

#include <cmath>

#include "framework/base_mass.h"
#include "framework/base_mechanical_state.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

class RigidBodyTest : public testing::DiagnosticsTest {};

TEST_F(RigidBodyTest, FallsAndSpinsAsNewtonSays) {
  // mass 2 kg, unit inertia diag(0.5, 0.25, 0.125) m² -> I = diag(1, 0.5, 0.25) kg m².
  auto scene = loadText(R"(<Node name="root" dt="0.01" gravity="0 -9.81 0">
  <EulerImplicitSolver/>
  <SparseLDLSolver/>
  <MechanicalObject name="frame" template="Rigid3d" position="1 2 3 0 0 0 1"/>
  <UniformMass name="mass" vertexMass="2 1 0.5 0 0 0 0.25 0 0 0 0.125"/>
  <ConstantForceField name="torque" force="0 0 0 0 0 0.5"/>
</Node>)");
  const int n = 100;
  const double h = 0.01, t = n * h;
  scene->step(n);
  auto* frame = dynamic_cast<Rigid3State*>(scene->root().findComponent("frame"));
  ASSERT_NE(frame, nullptr);
  const double g = -9.81, alpha = 0.5 / 0.25;  // rad/s²
  EXPECT_NEAR(frame->v()[0][1], g * t, 1e-10);
  EXPECT_NEAR(frame->v()[0][5], alpha * t, 1e-10);
  EXPECT_NEAR(frame->x()[0].center.y(), 2 + g * h * h * n * (n + 1) / 2, 1e-10);
  EXPECT_NEAR(frame->x()[0].center.x(), 1.0, 1e-12);
  const Eigen::AngleAxisd rotation(frame->x()[0].orientation);
  EXPECT_NEAR(rotation.angle(), alpha * h * h * n * (n + 1) / 2, 1e-9);
  EXPECT_NEAR(std::abs(rotation.axis().z()), 1.0, 1e-12);
  auto* mass = dynamic_cast<BaseMass*>(scene->root().findComponent("mass"));
  EXPECT_DOUBLE_EQ(mass->totalMass(), 2.0);
  // ½ m v² + ½ I ω²
  const double v = g * t, w = alpha * t;
  EXPECT_NEAR(mass->kineticEnergy(), 0.5 * 2 * v * v + 0.5 * 0.25 * w * w, 1e-9);
}

TEST_F(RigidBodyTest, FixedFrameStaysPut) {
  auto scene = loadText(R"(<Node name="root" gravity="0 -9.81 0">
  <EulerImplicitSolver/>
  <CGLinearSolver iterations="50" tolerance="1e-12" threshold="1e-30"/>
  <MechanicalObject name="frames" template="Rigid3d" position="0 0 0 0 0 0 1  1 0 0 0 0 0 1"/>
  <UniformMass totalMass="2"/>
  <FixedConstraint indices="1"/>
</Node>)");
  scene->step(10);
  auto* frames = dynamic_cast<Rigid3State*>(scene->root().findComponent("frames"));
  EXPECT_EQ(frames->x()[1].center, Vec3(1, 0, 0));
  EXPECT_EQ(frames->v()[1], Vec6::Zero());
  EXPECT_LT(frames->x()[0].center.y(), -0.001);
}

}  // namespace
}  // namespace haystack
