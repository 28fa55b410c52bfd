// Lagrangian constraints on mapped states: the rows reach the object that responds through the
// mappings' Jacobians (H_in = H_out J), as in SOFA, where constraints sit on collision or
// attachment points carried by a mapping. Checked against the same constraint written on the
// object itself (a mapped point on a node, an identity map, a chain of two mappings), on a point
// inside an element, and on a rigid pendulum hung by a point of a RigidMapping, whose period is
// the physical pendulum's. An object that no ODE solver integrates and that has no correction is a
// fixed anchor; an integrated one without a correction is an error.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "components/animationloop/free_motion_animation_loop.h"
#include "components/constraint/bilateral_lagrangian_constraint.h"
#include "framework/base_mechanical_state.h"
#include "framework/scene_graph_builder.h"
#include "framework/scene_loader.h"
#include "tests/derivative_checks.h"
#include "tests/fem_scenes.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

using testing::BoxMesh;
using testing::NodeContent;

/// A child node `node` holding one point `object` at `at` (m), carried by a BarycentricMapping.
NodeContent mappedPoint(const std::string& node, const std::string& object, const Vec3& at) {
  return [=](SceneNodeBuilder& parent) {
    SceneNodeBuilder& carried = parent.child(node);
    carried.add("MechanicalObject", object).set("position", at);
    carried.add("BarycentricMapping");
  };
}

/// A child node "copy" holding a copy "q" of `points`, carried by an IdentityMapping; `inside`
/// goes into it after the mapping.
NodeContent identityCopy(const std::vector<Vec3>& points, const NodeContent& inside = {}) {
  return [=](SceneNodeBuilder& parent) {
    SceneNodeBuilder& copy = parent.child("copy");
    copy.add("MechanicalObject", "q").set("position", points);
    copy.add("IdentityMapping");
    if (inside) inside(copy);
  };
}

class MappedConstraintTest : public testing::DiagnosticsTest {
 protected:
  BoxMesh mesh_{8, 2, 2, 0.16, 0.04, 0.04};

  Index tip() const { return mesh_.node(8, 2, 2); }

  /// The clamped beam sagging under gravity, one point held at `held` by a constraint to a
  /// point of node "anchor" (`anchor_extra` goes into it: nothing for a bare MechanicalObject,
  /// or a correction). `carried` is put inside the body node (mapped nodes); the constraint's
  /// object1 is `object1`, its index `index`.
  std::unique_ptr<Scene> beam(const NodeContent& carried, const std::string& object1, Index index,
                              const Vec3& held, const NodeContent& anchor_extra = {}) {
    SceneGraphBuilder scene;
    SceneNodeBuilder& root = scene.root();
    root.set("dt", 0.02).set("gravity", Vec3(0, -9.81, 0));
    root.add("FreeMotionAnimationLoop");
    root.add("GenericConstraintSolver").set("tolerance", 1e-12).set("maxIterations", 50);
    SceneNodeBuilder& body = root.child("body");
    body.add("EulerImplicitSolver").set("rayleighMass", 1).set("rayleighStiffness", 0.01);
    body.add("SparseLDLSolver");
    body.add("MeshTopology").set("position", mesh_.points).set("tetrahedra", mesh_.tetrahedra);
    body.add("MechanicalObject", "dofs");
    body.add("MeshMatrixMass").set("massDensity", 1000).set("lumping", true);
    body.add("FixedConstraint").set("indices", mesh_.face(0));
    body.add("TetrahedronFEMForceField").set("youngModulus", 30000).set("poissonRatio", 0.45);
    body.add("LinearSolverConstraintCorrection");
    if (carried) carried(body);
    SceneNodeBuilder& anchor = root.child("anchor");
    anchor.add("MechanicalObject", "point").set("position", held);
    if (anchor_extra) anchor_extra(anchor);
    root.add("BilateralLagrangianConstraint", "hold")
        .set("object1", object1)
        .set("object2", "@anchor/point")
        .set("first_point", index)
        .set("second_point", 0);
    return load(scene, "held.scn");
  }
  static const std::vector<Vec3>& x(Scene& s, const char* path = "/body/dofs") {
    return dynamic_cast<Vec3State*>(s.root().findComponent(path))->x();
  }
  /// Largest distance between the two runs' beams, and the beam's largest motion.
  std::pair<double, double> compare(Scene& a, Scene& b) const {
    double motion = 0, difference = 0;
    for (std::size_t i = 0; i < x(a).size(); ++i) {
      motion = std::max(motion, (x(a)[i] - mesh_.points[i]).norm());
      difference = std::max(difference, (x(a)[i] - x(b)[i]).norm());
    }
    return {difference, motion};
  }
};

TEST_F(MappedConstraintTest, Derivatives_BilateralLagrangianConstraint_Vec3d) {
  // Rows on the beam's tip and on a point mapped inside an element: H = ∂(x2 − x1)/∂x, exact
  // (the violation is linear in the positions). Checked per DoF and along random directions.
  auto s = beam(mappedPoint("carried", "points", Vec3(0.05, 0.013, 0.021)), "@body/carried/points",
                0, Vec3(0.05, 0.01, 0.02));
  s->step(3);  // away from the rest shape
  dynamic_cast<Vec3State*>(s->root().findComponent("/anchor/point"))->x()[0] +=
      Vec3(0.01, -0.02, 0.005);  // and the rows violated
  auto* hold = dynamic_cast<BaseConstraint*>(s->root().findComponent("hold"));
  ASSERT_NE(hold, nullptr);
  for (bool each_dof : {true, false}) {
    testing::ConstraintCheckOptions options;
    options.each_touched_dof = each_dof;
    options.epsilon = 1e-6;
    const auto r = testing::checkConstraint(*hold, options);
    EXPECT_EQ(r.rows, 3);
    EXPECT_TRUE(r.same_rows);
    EXPECT_EQ(r.directions, each_dof ? 6 : 1) << "3 DoFs of each point";
    EXPECT_GT(r.jacobian_norm, 1.0);
    EXPECT_GT(r.violations.norm(), 0.02);
    EXPECT_LT(r.worst(), 1e-9);
  }
}

TEST_F(MappedConstraintTest, APointMappedOntoANodeIsHeldAsTheNodeItself) {
  const Vec3 at = mesh_.points[tip()];
  auto direct = beam({}, "@body/dofs", tip(), at);
  auto barycentric = beam(mappedPoint("point", "p", at), "@body/point/p", 0, at);
  auto identity = beam(identityCopy(mesh_.points), "@body/copy/q", tip(), at);
  // Two mappings down: a point on the node, carried by the identity copy.
  auto chain =
      beam(identityCopy(mesh_.points, mappedPoint("point", "p", at)), "@body/copy/point/p", 0, at);
  for (int step = 0; step < 30; ++step) {
    direct->step();
    barycentric->step();
    identity->step();
    chain->step();
  }
  for (Scene* other : {barycentric.get(), identity.get(), chain.get()}) {
    const auto [difference, motion] = compare(*direct, *other);
    EXPECT_GT(motion, 1e-3) << "the beam sags between its clamp and its held tip";
    EXPECT_LT(difference, 1e-9 * motion);
    EXPECT_LT((x(*other)[tip()] - at).norm(), 1e-10);
  }
  // The mapped points followed the corrected beam.
  EXPECT_LT((x(*barycentric, "/body/point/p")[0] - at).norm(), 1e-10);
  EXPECT_LT((x(*chain, "/body/copy/point/p")[0] - at).norm(), 1e-10);
}

TEST_F(MappedConstraintTest, APointInsideAnElementStaysWhereItIsHeld) {
  // Not a node: the force is shared by the element's four nodes with the barycentric weights.
  const Vec3 at(0.151, 0.013, 0.027);
  auto held = beam(mappedPoint("point", "p", at), "@body/point/p", 0, at);
  for (int step = 0; step < 30; ++step) {
    held->step();
    EXPECT_LT((x(*held, "/body/point/p")[0] - at).norm(), 1e-9) << "step " << step;
  }
  double motion = 0;
  for (std::size_t i = 0; i < x(*held).size(); ++i)
    motion = std::max(motion, (x(*held)[i] - mesh_.points[i]).norm());
  EXPECT_GT(motion, 1e-4) << "the beam still sags between the clamp and the held point";
  auto* hold =
      dynamic_cast<components::BilateralLagrangianConstraint*>(held->root().findComponent("hold"));
  ASSERT_NE(hold, nullptr);
  EXPECT_LT(hold->forces()[0].y(), 0.0) << "the held point carries part of the weight";
}

TEST_F(MappedConstraintTest, ABareObjectIsAFixedAnchorAsAnObjectOfZeroCompliance) {
  const Vec3 at = mesh_.points[tip()];
  auto bare = beam({}, "@body/dofs", tip(), at);
  auto rigid = beam({}, "@body/dofs", tip(), at, [](SceneNodeBuilder& anchor) {
    anchor.add("UncoupledConstraintCorrection").set("compliance", 0);
  });
  for (int step = 0; step < 10; ++step) {
    bare->step();
    rigid->step();
  }
  EXPECT_EQ(x(*bare), x(*rigid));
  EXPECT_EQ(x(*bare, "/anchor/point")[0], at) << "the anchor does not move";
  int reports = 0;
  for (const auto& d : seen())
    if (d.message.find("which no ODE solver integrates") != std::string::npos) ++reports;
  EXPECT_EQ(reports, 1) << "reported once, not every step";
}

TEST_F(MappedConstraintTest, RowsOnAnIntegratedObjectWithoutACorrectionAreAnError) {
  auto scene = loadText(
      "<Node name=\"root\"><FreeMotionAnimationLoop/><GenericConstraintSolver/>"
      "<Node name=\"a\"><EulerImplicitSolver/><CGLinearSolver/>"
      "<MechanicalObject name=\"p\" position=\"0 0 0\"/><UniformMass/></Node>"
      "<Node name=\"b\"><MechanicalObject name=\"q\" position=\"0 0 1\"/></Node>"
      "<BilateralLagrangianConstraint object1=\"@a/p\" object2=\"@b/q\" first_point=\"0\" "
      "second_point=\"0\"/></Node>");
  expectDiagnostic("FreeMotionAnimationLoop");
  try {
    scene->step();
    ADD_FAILURE() << "no error";
  } catch (const SimulationError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("/a/p"), std::string::npos) << what;
    EXPECT_NE(what.find("has no constraint correction"), std::string::npos) << what;
  }
}

/// A rigid body (mass 1 kg, inertia per unit mass k² m²) hung from the origin by a point of a
/// RigidMapping at distance `length` from its centre, released at `angle` rad from the vertical
/// in the x-y plane. `correction`: the rigid node's constraint correction.
SceneGraphBuilder pendulum(double length, double angle, double k2, double dt,
                           const NodeContent& correction) {
  const Vec3 centre(length * std::sin(angle), -length * std::cos(angle), 0);
  SceneGraphBuilder scene;
  SceneNodeBuilder& root = scene.root();
  root.set("dt", dt).set("gravity", Vec3(0, -9.81, 0));
  root.add("FreeMotionAnimationLoop");
  root.add("GenericConstraintSolver").set("tolerance", 1e-14).set("maxIterations", 20);
  SceneNodeBuilder& body = root.child("body");
  body.add("EulerImplicitSolver").set("rayleighMass", 0).set("rayleighStiffness", 0);
  body.add("SparseLDLSolver").set("template", "CompressedRowSparseMatrixd");
  // Centre, then the identity quaternion (x y z w).
  body.add("MechanicalObject", "frame")
      .set("template", "Rigid3d")
      .set("position", std::vector<double>{centre.x(), centre.y(), centre.z(), 0, 0, 0, 1});
  // SOFA's "mass volume I11 ... I33": the inertia per unit mass (m²), row by row.
  body.add("UniformMass")
      .set("template", "Rigid3d")
      .set("vertexMass", std::vector<double>{1, 1, k2, 0, 0, 0, k2, 0, 0, 0, k2});
  correction(body);
  SceneNodeBuilder& hook = body.child("hook");
  hook.add("MechanicalObject", "point").set("template", "Vec3d").set("position", Vec3(-centre));
  hook.add("RigidMapping");
  root.child("pivot").add("MechanicalObject", "origin").set("position", Vec3(0, 0, 0));
  root.add("BilateralLagrangianConstraint")
      .set("object1", "@body/hook/point")
      .set("object2", "@pivot/origin")
      .set("first_point", 0)
      .set("second_point", 0);
  return scene;
}

TEST_F(MappedConstraintTest, ARigidBodyHungByAMappedPointSwingsAsAPhysicalPendulum) {
  // Small oscillations: ω² = g L / (L² + k²). Backward Euler keeps the period to O((ω dt)²)
  // (here 0.90841 s against 0.90829 s).
  const double length = 0.2, k2 = 1e-3, dt = 1e-3, g = 9.81;
  const double period = 2 * M_PI / std::sqrt(g * length / (length * length + k2));
  auto scene =
      load(pendulum(length, 0.05, k2, dt,
                    [](SceneNodeBuilder& body) { body.add("LinearSolverConstraintCorrection"); }),
           "pendulum.scn");
  auto* frame = dynamic_cast<Rigid3State*>(scene->root().findComponent("/body/frame"));
  auto* hook = dynamic_cast<Vec3State*>(scene->root().findComponent("/body/hook/point"));
  ASSERT_NE(frame, nullptr);
  ASSERT_NE(hook, nullptr);
  // Upward crossings of the centre's x through 0 (linearly interpolated), over 2.5 periods.
  std::vector<double> crossings;
  double previous = frame->x()[0].center.x();
  const int steps = static_cast<int>(2.5 * period / dt);
  for (int step = 1; step <= steps; ++step) {
    scene->step();
    const double now = frame->x()[0].center.x();
    if (previous < 0 && now >= 0)
      crossings.push_back(dt * (step - 1 + previous / (previous - now)));
    previous = now;
    ASSERT_LT(hook->x()[0].norm(), 1e-7) << "the hook stays on the pivot, step " << step;
    ASSERT_NEAR(frame->x()[0].center.norm(), length, 1e-6) << "the body stays rigid, step " << step;
  }
  ASSERT_GE(crossings.size(), 2u);
  const double measured = crossings.back() - crossings[crossings.size() - 2];
  EXPECT_NEAR(measured, period, 1e-3 * period)
      << "measured " << measured << " s, expected " << period << " s";
  // The body turned about z only, as far as the swing went.
  const Eigen::AngleAxisd turn(frame->x()[0].orientation);
  EXPECT_GT(std::abs(turn.axis().z()), 1 - 1e-9);
}

TEST_F(MappedConstraintTest, AnUncoupledCorrectionOfARigidBodyMovesItsMappedPoints) {
  // SOFA's usual set-up: a rigid object with an UncoupledConstraintCorrection; its carried
  // points are mapped again after the correction.
  auto scene =
      load(pendulum(0.2, 0.3, 1e-3, 0.01,
                    [](SceneNodeBuilder& body) {
                      body.add("UncoupledConstraintCorrection")
                          .set("compliance", std::vector<double>{0.01, 0.05, 0, 0, 0.05, 0, 0.05});
                    }),
           "uncoupled.scn");
  auto* frame = dynamic_cast<Rigid3State*>(scene->root().findComponent("/body/frame"));
  auto* hook = dynamic_cast<Vec3State*>(scene->root().findComponent("/body/hook/point"));
  const Vec3 offset = hook->x()[0] - frame->x()[0].center;  // body frame = world at rest
  for (int step = 0; step < 50; ++step) {
    scene->step();
    const Rigid3& f = frame->x()[0];
    EXPECT_LT((hook->x()[0] - (f.center + f.orientation * offset)).norm(), 1e-14)
        << "the point follows its frame, step " << step;
  }
  EXPECT_GT((frame->x()[0].center - Vec3(0.2 * std::sin(0.3), -0.2 * std::cos(0.3), 0)).norm(),
            1e-3)
      << "the body moved";
  EXPECT_LT(hook->x()[0].norm(), 1e-3) << "the hook is held near the pivot";
}

}  // namespace
}  // namespace haystack
