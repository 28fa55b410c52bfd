// RigidMapping (Rigid3d → Vec3d): positions and velocities of points carried by frames (local
// offsets, world positions with globalToLocalCoords, one frame per point), Jᵀ as the adjoint of
// J, J against finite differences, and through the solver: a force on a carried point pushes
// and turns a free body as Newton–Euler says, a body hung by a spring from a point settles below
// it, and reset() replays a run.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "components/mapping/rigid_mapping.h"
#include "framework/mechanical_system.h"
#include "tests/derivative_checks.h"
#include "tests/spring_scenes.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

using components::RigidMapping;

class RigidMappingTest : public testing::DiagnosticsTest {};

template <class T>
T* find(Scene& scene, const std::string& path) {
  auto* c = dynamic_cast<T*>(scene.root().findComponent(path));
  EXPECT_NE(c, nullptr) << path;
  return c;
}

const Quat kTurn0(Eigen::AngleAxisd(0.8, Vec3(1, 2, -1).normalized()));
const Quat kTurn1(Eigen::AngleAxisd(-2.1, Vec3(0, 1, 3).normalized()));
const Vec3 kCenter0(0.1, -0.2, 0.3), kCenter1(-0.4, 0.5, 0.05);

/// Rigid3d positions as SOFA lists them: each frame's centre (m), then its quaternion x y z w.
std::vector<double> rigidPositions(const std::vector<std::pair<Vec3, Quat>>& frames) {
  std::vector<double> out;
  for (const auto& [c, q] : frames)
    out.insert(out.end(), {c.x(), c.y(), c.z(), q.x(), q.y(), q.z(), q.w()});
  return out;
}

/// Two frames, and a child node of three points with a RigidMapping holding `attributes`.
SceneGraphBuilder twoFrames(const std::vector<Vec3>& points, const SceneAttributes& attributes) {
  SceneGraphBuilder scene;
  scene.root().set("gravity", Vec3(0, 0, 0));
  SceneNodeBuilder& body = scene.root().child("body");
  body.add("MechanicalObject", "frames")
      .set("template", "Rigid3d")
      .set("position", rigidPositions({{kCenter0, kTurn0}, {kCenter1, kTurn1}}));
  SceneNodeBuilder& carried = body.child("points");
  carried.add("MechanicalObject", "points").set("template", "Vec3d").set("position", points);
  carried.add("RigidMapping", "map").set(attributes);
  return scene;
}

const std::vector<Vec3> kOffsets = {Vec3(0.1, 0, 0), Vec3(0, 0.2, -0.1), Vec3(0.3, -0.1, 0.2)};

TEST_F(RigidMappingTest, PointsFollowTheirFrames) {
  auto scene = load(twoFrames(kOffsets, {{"rigidIndexPerPoint", std::vector<int>{0, 1, 1}}}));
  auto* frames = find<Rigid3State>(*scene, "/body/frames");
  auto* points = find<Vec3State>(*scene, "/body/points/points");
  auto* map = find<RigidMapping>(*scene, "/body/points/map");
  const Rigid3 f[2] = {frames->x()[0], frames->x()[1]};
  const int frame_of[3] = {0, 1, 1};
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(map->frames()[i], static_cast<Index>(frame_of[i]));
    const Rigid3& fr = f[frame_of[i]];
    EXPECT_LT((points->x()[i] - (fr.center + fr.orientation * kOffsets[i])).norm(), 1e-15) << i;
  }
  // Velocities: v + ω × r.
  auto& v = frames->vec(DerivVec::kVelocity);
  v[0] << 1, 2, 3, 0.4, -0.5, 0.6;
  v[1] << -1, 0, 2, 2, 1, -3;
  map->apply();
  for (int i = 0; i < 3; ++i) {
    const Rigid3& fr = f[frame_of[i]];
    const Vec6& w = v[frame_of[i]];
    const Vec3 expected = w.head<3>() + w.tail<3>().cross(fr.orientation * kOffsets[i]);
    EXPECT_LT((points->v()[i] - expected).norm(), 1e-14) << i;
  }
  // The same frame for every point: `index`.
  auto one = load(twoFrames(kOffsets, {{"index", 1}}));
  const auto& p1 = find<Vec3State>(*one, "/body/points/points")->x();
  for (int i = 0; i < 3; ++i)
    EXPECT_LT((p1[i] - (kCenter1 + kTurn1.normalized() * kOffsets[i])).norm(), 1e-15);
}

TEST_F(RigidMappingTest, GlobalToLocalCoordsKeepsTheWorldPositionsAndFollows) {
  const std::vector<Vec3> given = {Vec3(0.2, 0.1, 0), Vec3(-0.3, 0.4, 0.2), Vec3(1, 1, 1)};
  auto scene = load(twoFrames(
      given, {{"rigidIndexPerPoint", std::vector<int>{1, 0, 1}}, {"globalToLocalCoords", 1}}));
  auto* frames = find<Rigid3State>(*scene, "/body/frames");
  auto* points = find<Vec3State>(*scene, "/body/points/points");
  auto* map = find<RigidMapping>(*scene, "/body/points/map");
  for (int i = 0; i < 3; ++i) EXPECT_LT((points->x()[i] - given[i]).norm(), 1e-15) << i;
  const Rigid3 f1 = frames->x()[1];
  EXPECT_LT((map->offsets()[0] - f1.orientation.conjugate() * (given[0] - f1.center)).norm(),
            1e-15);
  // Turn and move frame 1: its points turn about its origin, rigidly.
  const Quat g(Eigen::AngleAxisd(1.0, Vec3::UnitZ()));
  const Vec3 shift(0.5, 0, -0.25);
  frames->x()[1].center = f1.center + shift;
  frames->x()[1].orientation = g * f1.orientation;
  map->apply();
  for (int i : {0, 2})
    EXPECT_LT((points->x()[i] - (f1.center + shift + g * (given[i] - f1.center))).norm(), 1e-14);
  EXPECT_LT((points->x()[1] - given[1]).norm(), 1e-15) << "frame 0 did not move";
}

TEST_F(RigidMappingTest, Derivatives_RigidMapping_Rigid3d_Vec3d) {
  // Perturbations applied as the solver applies them: x ← x ⊕ ε d (world rotation vectors).
  for (const std::vector<int>& frames : {std::vector<int>{0, 1, 0}, std::vector<int>{1, 0, 1}}) {
    SCOPED_TRACE("rigidIndexPerPoint " + SceneValue(frames).text());
    auto scene = load(twoFrames(kOffsets, {{"rigidIndexPerPoint", frames}}));
    auto* map = find<RigidMapping>(*scene, "/body/points/map");
    testing::expectMappingDerivatives(*map, 1e-9);
  }
}

TEST_F(RigidMappingTest, JacobianTransposeGivesTheForceAndTorqueAboutEachFrame) {
  auto scene = load(twoFrames(kOffsets, {{"rigidIndexPerPoint", std::vector<int>{0, 1, 0}}}));
  auto* frames = find<Rigid3State>(*scene, "/body/frames");
  auto* points = find<Vec3State>(*scene, "/body/points/points");
  auto* map = find<RigidMapping>(*scene, "/body/points/map");
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  Eigen::VectorXd f(9);
  for (auto& c : f) c = g(rng);
  frames->clear(DerivVec::kForce);
  points->deriv(DerivVec::kForce) = f;
  map->applyJT(DerivVec::kForce);
  const Vec3 r2 = points->x()[2] - frames->x()[0].center;
  const Vec3 r0 = points->x()[0] - frames->x()[0].center;
  const Vec3 f0 = f.segment<3>(0), f2 = f.segment<3>(6);
  EXPECT_LT((frames->f()[0].head<3>() - (f0 + f2)).norm(), 1e-14);
  EXPECT_LT((frames->f()[0].tail<3>() - (r0.cross(f0) + r2.cross(f2))).norm(), 1e-14);
}

/// A free rigid body (mass 2 kg, inertia diag(0.1, 0.2, 0.3) kg m² in its frame, turned) with
/// a point carried at `offset` holding `extra`; `body_extra` goes into the body's node.
SceneGraphBuilder body(const testing::NodeContent& solver, const Vec3& offset,
                       const testing::NodeContent& extra,
                       const testing::NodeContent& body_extra = nullptr,
                       const Vec3& gravity = Vec3(0, 0, 0)) {
  SceneGraphBuilder scene;
  scene.root().set("dt", 0.01).set("gravity", gravity);
  SceneNodeBuilder& node = scene.root().child("body");
  node.add("EulerImplicitSolver", "ode").set("rayleighMass", 2);
  solver(node);
  node.add("MechanicalObject", "frame")
      .set("template", "Rigid3d")
      .set("position", rigidPositions({{kCenter0, kTurn0}}));
  // SOFA's rigid mass: the mass, the volume, then the inertia matrix per unit mass (row by row).
  node.add("UniformMass", "mass")
      .set("vertexMass", std::vector<double>{2, 1, 0.05, 0, 0, 0, 0.1, 0, 0, 0, 0.15});
  if (body_extra) body_extra(node);
  SceneNodeBuilder& handle = node.child("handle");
  handle.add("MechanicalObject", "point").set("template", "Vec3d").set("position", offset);
  handle.add("RigidMapping", "map");
  extra(handle);
  return scene;
}

TEST_F(RigidMappingTest, ForceOnACarriedPointPushesAndTurnsTheBody) {
  // One step of backward Euler from rest with a constant force F on the point at r = R p:
  // ((1 + h rm) M) dv = h [F; r × F] (no stiffness), so v = h/(1 + h rm) M⁻¹ [F; r × F].
  const Vec3 offset(0.3, -0.1, 0.2), force(1.0, -2.0, 0.5);
  for (const testing::LinearSolverCase& linear : {testing::kDirectSolver, testing::kConvergedCG}) {
    const char* solver = linear.label;
    auto scene = load(body(linear.add, offset, [&](SceneNodeBuilder& handle) {
      handle.add("ConstantForceField", "push").set("force", force);
    }));
    auto* frame = find<Rigid3State>(*scene, "/body/frame");
    const Mat3 r0 = frame->x()[0].orientation.toRotationMatrix();
    const Vec3 lever = r0 * offset;
    scene->step(1);
    const double h = 0.01, scale = h / (1 + h * 2);
    const Mat3 inertia = r0 * Vec3(0.1, 0.2, 0.3).asDiagonal() * r0.transpose();
    const Vec3 v = scale * force / 2, w = scale * inertia.inverse() * lever.cross(force);
    EXPECT_LT((frame->v()[0].head<3>() - v).norm(), 1e-12 * v.norm()) << solver;
    EXPECT_LT((frame->v()[0].tail<3>() - w).norm(), 1e-10 * w.norm()) << solver;
    EXPECT_LT((frame->x()[0].center - (kCenter0 + h * v)).norm(), 1e-14);
    const Quat turned = Quat(Eigen::AngleAxisd(h * w.norm(), w.normalized())) * kTurn0;
    EXPECT_LT(turned.angularDistance(frame->x()[0].orientation), 1e-12);
    // The carried point went with the body.
    auto* point = find<Vec3State>(*scene, "/body/handle/point");
    EXPECT_LT((point->x()[0] - (frame->x()[0].center + frame->x()[0].orientation * offset)).norm(),
              1e-15);
  }
}

TEST_F(RigidMappingTest, BodyHungByASpringSettlesBelowTheAnchor) {
  // A 2 kg body hung from a fixed anchor by a zero-length spring (k = 1000 N/m) on a point 0.2 m
  // from its centre, released with that point level with the centre: it swings, is damped, and
  // settles with its centre right below the anchor, the point above the centre, the spring
  // stretched by m g / k.
  const Vec3 anchor = kCenter0 + kTurn0 * Vec3(0.2, 0, 0);
  const auto anchor_node = [&](SceneNodeBuilder& body_node) {
    SceneNodeBuilder& node = body_node.child("anchor");
    node.add("MechanicalObject", "anchor").set("template", "Vec3d").set("position", anchor);
    node.add("FixedConstraint").set("indices", 0);
  };
  const auto spring = [](SceneNodeBuilder& handle) {
    handle.add("StiffSpringForceField", "spring")
        .set("object1", "@../anchor/anchor")
        .set("object2", "@point")
        .set("spring", "0 0 1000 0 0");  // points 0 and 0, 1000 N/m, no damping, rest length 0
  };
  auto scene = load(
      body(testing::kDirectSolver.add, Vec3(0.2, 0, 0), spring, anchor_node, Vec3(0, -9.81, 0)));
  auto* frame = find<Rigid3State>(*scene, "/body/frame");
  auto* point = find<Vec3State>(*scene, "/body/handle/point");
  scene->step(2000);
  const double stretch = 2 * 9.81 / 1000;
  const Vec3 centre = frame->x()[0].center;
  EXPECT_LT((point->x()[0] - (anchor - Vec3(0, stretch, 0))).norm(), 1e-6);
  EXPECT_LT((centre - (anchor - Vec3(0, stretch + 0.2, 0))).norm(), 1e-6);
  EXPECT_LT(frame->v()[0].norm(), 1e-6) << "settled";
  // reset() replays the same run.
  scene->reset();
  EXPECT_LT((point->x()[0] - anchor).norm(), 1e-15);
  scene->step(2000);
  EXPECT_EQ(frame->x()[0].center, centre);
}

TEST_F(RigidMappingTest, SofaTemplateSpellingIsAccepted) {
  for (const char* spelling : {"Rigid3d,Vec3d", "Rigid3,Vec3", "Rigid3,Vec3d"}) {
    auto scene = load(twoFrames(kOffsets, {{"template", spelling}, {"index", 0}}));
    EXPECT_NE(find<RigidMapping>(*scene, "/body/points/map"), nullptr) << spelling;
  }
}

}  // namespace
}  // namespace haystack
