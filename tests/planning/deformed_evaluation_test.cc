#include "plugins/planning/deformed_evaluation.h"

#include <gtest/gtest.h>

#include <chrono>
#include <ctime>
#include <iostream>

#include "tests/planning/planning_shapes.h"

namespace haystack::planning {
namespace {

using testing::gridSkin;
using testing::rectangle;
using testing::tube;
using testing::uvSphere;

constexpr double kDepth = 0.06;  // m

TriangleSurface moved(TriangleSurface s, const Vec3& by) {
  for (Vec3& p : s.points) p += by;
  return s;
}

PlanningGeometry scene() {
  PlanningGeometry g;
  g.skin = gridSkin(0.1, 40);
  g.target = uvSphere(Vec3(0, 0, -kDepth), 0.01, Vec3::UnitZ(), 16, 32, Vec3::UnitX(),
                      "/Liver/Tumour/surface");
  // A vessel 12 mm from the vertical path (its surface 10 mm), a rib 15 mm on the other side.
  g.vessels.push_back(tube(Vec3(0.012, -0.05, -0.03), Vec3(0.012, 0.05, -0.03), 0.002, 32,
                           -Vec3::UnitX(), "/Liver/PortalVein/surface"));
  g.bones.push_back(
      rectangle(Vec3(-0.015, -0.05, -0.05), Vec3(0, 0.1, 0), Vec3(0, 0, 0.04), "/Ribs/surface"));
  return g;
}

/// A needle from 2 cm above the skin down the z axis to the depth `tip_depth`, 21 points.
std::vector<Vec3> straightNeedle(double tip_depth) {
  std::vector<Vec3> needle;
  for (int i = 0; i <= 20; ++i) needle.push_back(Vec3(0, 0, 0.02 - (0.02 + tip_depth) * i / 20));
  return needle;
}

/// The insertion with G_D = G_S with the target and the vessels moved by `shift`.
SimulatedInsertion insertion(const PlanningGeometry& g, const std::vector<Vec3>& needle,
                             const Vec3& shift) {
  SimulatedInsertion in;
  in.settings.entry = Vec3::Zero();
  in.settings.direction = -Vec3::UnitZ();
  in.settings.depth = kDepth;
  in.needle = needle;
  in.deformed = g;
  in.deformed.target = moved(g.target, shift);
  for (TriangleSurface& v : in.deformed.vessels) v = moved(v, shift);
  in.steps = 123;
  in.setup_seconds = 0.5;
  in.simulation_seconds = 2.5;
  in.stop = "left target";
  return in;
}

TEST(PlanningDeformedEvaluation, ReachedTarget) {
  const PlanningGeometry g = scene();
  PlanningParameters p;
  p.weights = {1, 2, 3, 4};
  const StaticEnvironment env(g, p);
  const Vec3 shift(0.002, 0, 0);
  const SimulatedInsertion in = insertion(g, straightNeedle(kDepth), shift);
  const Evaluation e = evaluateDeformed(in, env);
  EXPECT_EQ(e.outcome, Outcome::kReachedTarget) << e.reason;
  EXPECT_TRUE(e.reached());
  EXPECT_EQ(e.reason, "");
  EXPECT_NEAR((e.tip - Vec3(0, 0, -kDepth)).norm(), 0, 1e-15);
  EXPECT_NEAR((e.target_centre_before - Vec3(0, 0, -kDepth)).norm(), 0, 1e-12);
  EXPECT_NEAR((e.target_centre_after - Vec3(0.002, 0, -kDepth)).norm(), 0, 1e-12);
  EXPECT_NEAR((e.closest_on_path - Vec3(0, 0, -kDepth)).norm(), 0, 1e-12);
  EXPECT_NEAR(e.distance_to_centre, 0.002, 1e-12);
  // f1 on the moved vessel: its surface 10 + 2 mm from the needle's axis; f2: the rib at 15 mm.
  EXPECT_NEAR(e.terms.vessels, 1 - (0.012 - p.needle_radius) / p.vessel_distance, 1e-10);
  EXPECT_NEAR(e.terms.bones, 1 - (0.015 - p.needle_radius) / p.bone_distance, 1e-10);
  // f3: the ellipsoid centred at the tip along -z, covering the moved target and its margin.
  const TriangleSurface grown = inflateSurface(in.deformed.target, p.ablation_margin);
  const AblationZone zone =
      ablationZoneAt(grown.points, e.tip, -Vec3::UnitZ(), p.ablation_aspect, 0);
  const double f3 = 1 - enclosedVolume(grown.points, grown.triangles).volume / zone.volume;
  EXPECT_NEAR(e.terms.ablation, f3, 1e-12);
  // f4: the needle's length in the body (from its frame at the entry point to the tip).
  EXPECT_NEAR(e.terms.depth, kDepth / p.max_depth, 1e-12);
  EXPECT_NEAR(e.f(),
              (e.terms.vessels + 2 * e.terms.bones + 3 * e.terms.ablation + 4 * e.terms.depth) / 10,
              1e-15);
  EXPECT_LT(e.f(), 1);
  // What the simulation gave is passed on.
  EXPECT_EQ(e.steps, 123);
  EXPECT_EQ(e.setup_seconds, 0.5);
  EXPECT_EQ(e.simulation_seconds, 2.5);
  EXPECT_EQ(e.needle.size(), 21u);
  EXPECT_EQ(e.settings.depth, kDepth);
}

TEST(PlanningDeformedEvaluation, MissedTarget) {
  const PlanningGeometry g = scene();
  const StaticEnvironment env(g, PlanningParameters{});
  // The tip 5 mm short of the moved target's top.
  const Evaluation e =
      evaluateDeformed(insertion(g, straightNeedle(0.045), Vec3(0, 0, -0.005)), env);
  EXPECT_EQ(e.outcome, Outcome::kMissedTarget);
  EXPECT_EQ(e.f(), 1);
  EXPECT_NE(e.reason.find("missed the target: the tip (0.0, 0.0, -45.0) mm is 10.0 mm outside it"),
            std::string::npos)
      << e.reason;
  EXPECT_NEAR(e.distance_to_centre, 0.02, 1e-12);  // from the tip to C_D = (0, 0, -65) mm
  EXPECT_LT(e.terms.ablation, 1);                  // kept for information
  EXPECT_GT(e.terms.ablation, 0);
}

TEST(PlanningDeformedEvaluation, HitObstacles) {
  const PlanningGeometry g = scene();
  const StaticEnvironment env(g, PlanningParameters{});
  // A vessel of G_D moved across the needle (its top at z = -28 mm, on a vertex of the needle).
  SimulatedInsertion in = insertion(g, straightNeedle(kDepth), Vec3::Zero());
  in.deformed.vessels.push_back(tube(Vec3(0, -0.05, -0.03), Vec3(0, 0.05, -0.03), 0.002, 32,
                                     -Vec3::UnitX(), "/Liver/HepaticVeins/surface"));
  Evaluation e = evaluateDeformed(in, env);
  EXPECT_EQ(e.outcome, Outcome::kHitObstacle);
  EXPECT_EQ(e.reason, "crossed /Liver/HepaticVeins/surface at (0.0, 0.0, -28.0) mm");
  EXPECT_EQ(e.f(), 1);
  EXPECT_EQ(e.terms.vessels, 1);  // the needle touches it: clearance 0
  // Passing 0.3 mm from it (the needle's radius is 0.635 mm) is a hit too; 1 mm is not.
  for (double gap : {0.0003, 0.001}) {
    in.deformed.vessels.back() =
        tube(Vec3(0.002 + gap, -0.05, -0.03), Vec3(0.002 + gap, 0.05, -0.03), 0.002, 32,
             -Vec3::UnitX(), "/Liver/HepaticVeins/surface");
    e = evaluateDeformed(in, env);
    EXPECT_EQ(e.outcome, gap < 0.000635 ? Outcome::kHitObstacle : Outcome::kReachedTarget)
        << gap << " " << e.reason;
  }
  // An organ of G_D, and the first along the needle when there are two.
  in = insertion(g, straightNeedle(kDepth), Vec3::Zero());
  in.deformed.organs.push_back(uvSphere(Vec3(0, 0, -0.04), 0.004, Vec3::UnitZ(), 8, 16,
                                        Vec3::UnitX(), "/Gallbladder/surface"));
  in.deformed.vessels.push_back(tube(Vec3(0, -0.05, -0.02), Vec3(0, 0.05, -0.02), 0.002, 32,
                                     -Vec3::UnitX(), "/Liver/HepaticVeins/surface"));
  e = evaluateDeformed(in, env);
  EXPECT_EQ(e.outcome, Outcome::kHitObstacle);
  EXPECT_EQ(e.reason, "crossed /Liver/HepaticVeins/surface at (0.0, 0.0, -18.0) mm");
  in.deformed.vessels.pop_back();
  e = evaluateDeformed(in, env);
  EXPECT_EQ(e.reason, "crossed /Gallbladder/surface at (0.0, 0.0, -36.0) mm");
  // A bent needle through the (static) rib.
  std::vector<Vec3> bent = straightNeedle(0.03);
  bent.push_back(Vec3(-0.02, 0, -0.04));
  in = insertion(g, bent, Vec3::Zero());
  e = evaluateDeformed(in, env);
  EXPECT_EQ(e.outcome, Outcome::kHitObstacle);
  EXPECT_EQ(e.reason.rfind("crossed /Ribs/surface at (-15.0, 0.0, -37.5) mm", 0), 0u) << e.reason;
  // The controller's word on a bone comes first.
  in = insertion(g, straightNeedle(kDepth), Vec3::Zero());
  in.hit_bone = "hit /Ribs/surface at (1.0, 2.0, 3.0) mm";
  e = evaluateDeformed(in, env);
  EXPECT_EQ(e.outcome, Outcome::kHitObstacle);
  EXPECT_EQ(e.reason, in.hit_bone);
  EXPECT_EQ(e.f(), 1);
}

TEST(PlanningDeformedEvaluation, FailedSimulation) {
  const PlanningGeometry g = scene();
  const StaticEnvironment env(g, PlanningParameters{});
  SimulatedInsertion in = insertion(g, straightNeedle(kDepth), Vec3::Zero());
  in.failure = "the simulation diverged at step 12";
  Evaluation e = evaluateDeformed(in, env);
  EXPECT_EQ(e.outcome, Outcome::kFailed);
  EXPECT_EQ(e.reason, in.failure);
  EXPECT_EQ(e.f(), 1);
  in.failure.clear();
  in.needle.resize(1);
  e = evaluateDeformed(in, env);
  EXPECT_EQ(e.outcome, Outcome::kFailed);
  EXPECT_EQ(e.reason, "the simulation gave no needle (1 points)");
}

TEST(PlanningDeformedEvaluation, AblationAlongTheLastSegment) {
  const PlanningGeometry g = scene();
  const PlanningParameters p;
  const StaticEnvironment env(g, p);
  // A needle bent at 40 mm, its last segment 20° off the vertical, its tip at the centre.
  std::vector<Vec3> needle = {Vec3(0, 0, 0.02), Vec3(0, 0, 0)};
  const Vec3 last = Vec3(std::sin(0.35), 0, -std::cos(0.35));
  const Vec3 tip(0, 0, -kDepth);
  needle.push_back(tip - 0.02 * last);
  needle.push_back(tip);
  const Evaluation e = evaluateDeformed(insertion(g, needle, Vec3::Zero()), env);
  ASSERT_EQ(e.outcome, Outcome::kReachedTarget) << e.reason;
  const TriangleSurface grown = inflateSurface(g.target, p.ablation_margin);
  const double vq = enclosedVolume(grown.points, grown.triangles).volume;
  const double along_last =
      ablationCost(vq, ablationZoneAt(grown.points, tip, last, p.ablation_aspect, 0).volume);
  EXPECT_NEAR(e.terms.ablation, along_last, 1e-12);
}

TEST(PlanningDeformedEvaluation, FastOnDatasetDS1) {
  // DS1's default straight approach (dataset.json), G_D its anatomy moved 3 mm.
  const PlanningGeometry g = testing::ds1Geometry();
  const StaticEnvironment env(g, PlanningParameters{});
  const Vec3 entry(-0.047644142823936836, 0.023411704455422847, -0.0014581049792383727);
  const Vec3 direction(0, -0.12408075237191098, -0.9922721234070927);
  std::vector<Vec3> needle;
  for (int i = 0; i <= 40; ++i) needle.push_back(entry + (-0.02 + 0.06 * i / 40.0) * direction);
  // The needle moved with the anatomy: its tip where the static path's would be.
  const Vec3 shift(0.003, -0.001, 0.002);
  for (Vec3& x : needle) x += shift;
  SimulatedInsertion in = insertion(g, needle, shift);
  int vessel_triangles = 0;
  for (const TriangleSurface& v : in.deformed.vessels) vessel_triangles += int(v.triangles.size());
  const int n = 50;
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  Evaluation e;
  for (int i = 0; i < n; ++i) e = evaluateDeformed(in, env);
  const double each =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / n;
  const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC / n;
  std::cout << "evaluateDeformed on DS1 (" << vessel_triangles << " vessel triangles, "
            << g.target.triangles.size() << " target triangles): " << each * 1e3 << " ms wall, "
            << cpu * 1e3 << " ms processor; " << outcomeName(e.outcome) << ", f " << e.f()
            << ", |E_D - C_D| " << e.distance_to_centre * 1e3 << " mm\n";
  EXPECT_EQ(e.outcome, Outcome::kReachedTarget) << e.reason;
  EXPECT_LT(e.distance_to_centre, 0.001);
  EXPECT_LT(cpu, 0.010 * testing::kSlowdown);  // processor time: the machine may be shared
}

}  // namespace
}  // namespace haystack::planning
