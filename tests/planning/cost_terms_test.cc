#include "plugins/planning/cost_terms.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "tests/planning/planning_shapes.h"

namespace haystack::planning {
namespace {

using testing::gridSkin;
using testing::rectangle;
using testing::reversed;
using testing::tube;
using testing::uvSphere;

constexpr double kDepth = 0.06;   // m, the target sphere's centre below the skin
constexpr double kRadius = 0.01;  // m, its radius

TriangleSurface targetSphere(double depth = kDepth) {
  return uvSphere(Vec3(0, 0, -depth), kRadius, Vec3::UnitZ(), 32, 64, Vec3::UnitX(),
                  "/Liver/Tumour/surface");
}

PlanningGeometry flatScene() {
  PlanningGeometry g;
  g.skin = gridSkin(0.15, 60);
  g.target = targetSphere();
  return g;
}

TEST(PlanningCostTerms, TargetCentreAndVolume) {
  const Vec3 o(5, 5, 5);
  const std::vector<Vec3> points = {o, o + Vec3(1, 0, 0), o + Vec3(0, 2, 0), o + Vec3(0, 0, 3)};
  const std::vector<Triangle> outward = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  for (bool flip : {false, true}) {
    std::vector<Triangle> t = outward;
    if (flip)
      for (Triangle& x : t) std::swap(x[1], x[2]);
    const EnclosedVolume v = enclosedVolume(points, t);
    EXPECT_NEAR(v.volume, 1, 1e-12);
    EXPECT_EQ(v.outward, !flip);
    EXPECT_NEAR((v.centroid - (o + Vec3(0.25, 0.5, 0.75))).norm(), 0, 1e-12);
  }
  // A sphere's centre, far from the origin.
  const TriangleSurface s =
      uvSphere(Vec3(1.5, -2, 3), 0.02, Vec3(0, 0.6, 0.8), 16, 32, Vec3::UnitX(), "s");
  const EnclosedVolume v = enclosedVolume(s.points, s.triangles);
  EXPECT_NEAR((v.centroid - Vec3(1.5, -2, 3)).norm(), 0, 1e-12);
  EXPECT_NEAR(v.volume, 4.0 / 3 * std::numbers::pi * 0.02 * 0.02 * 0.02, 0.02 * v.volume);
}

TEST(PlanningCostTerms, InflatedSphere) {
  const TriangleSurface s = targetSphere();
  for (const TriangleSurface& input : {s, reversed(s)}) {
    const TriangleSurface grown = inflateSurface(input, 0.005);
    // Each vertex moves 5 mm along a normal within a degree or two of the radius.
    for (const Vec3& p : grown.points) {
      const double r = (p - Vec3(0, 0, -kDepth)).norm();
      EXPECT_GT(r, kRadius + 0.005 * 0.999);
      EXPECT_LE(r, kRadius + 0.005 + 1e-15);
    }
    const double v = enclosedVolume(grown.points, grown.triangles).volume;
    EXPECT_NEAR(v, 4.0 / 3 * std::numbers::pi * std::pow(0.015, 3), 0.01 * v);
  }
}

TEST(PlanningCostTerms, AblationOfACentredSphere) {
  // The sphere's poles on the needle's line: a ring of points on its equator.
  const TriangleSurface s = targetSphere();
  const double v_q = enclosedVolume(s.points, s.triangles).volume;
  for (double k : {1.0, 1.5, 2.0}) {
    const AblationZone z = fitAblationZone(s.points, Vec3::Zero(), -Vec3::UnitZ(), k);
    EXPECT_NEAR(z.depth, kDepth, 1e-9) << k;     // the centre's depth
    EXPECT_NEAR(z.radius, kRadius, 1e-12) << k;  // the sphere's radius
    EXPECT_NEAR(z.volume, 4.0 / 3 * std::numbers::pi * k * std::pow(kRadius, 3), 1e-18);
    const double f3 = ablationCost(v_q, z.volume);
    // 1 - 1/k up to the polygon (its volume is 0.4% under the sphere's).
    const double sphere = 4.0 / 3 * std::numbers::pi * std::pow(kRadius, 3);
    EXPECT_NEAR(f3, 1 - v_q / sphere / k, 1e-12) << k;
    EXPECT_NEAR(f3, 1 - 1 / k, 0.005) << k;
    EXPECT_GE(f3, 1 - 1 / k);
    // The depth is the minimiser: a little off it, the zone is larger.
    for (double dt : {-1e-4, 1e-4})
      EXPECT_GT(ablationZoneAt(s.points, Vec3::Zero(), -Vec3::UnitZ(), k, kDepth + dt).radius,
                z.radius);
  }
}

TEST(PlanningCostTerms, AblationOffAxis) {
  // A sphere whose centre is e from the line: s = e + R whatever k (its farthest point, a pole
  // here, decides), at the centre's depth.
  const double e = 0.02;
  const TriangleSurface s =
      uvSphere(Vec3(e, 0, -kDepth), kRadius, Vec3::UnitX(), 16, 32, Vec3::UnitZ(), "off");
  for (double k : {1.0, 1.5, 3.0}) {
    const AblationZone z = fitAblationZone(s.points, Vec3::Zero(), -Vec3::UnitZ(), k);
    EXPECT_NEAR(z.depth, kDepth, 1e-9) << k;
    EXPECT_NEAR(z.radius, e + kRadius, 1e-12) << k;
  }
  // Two points: the minimum where their parabolas cross, t = (a1 + a2)/2 + k²(r2² - r1²) /
  // (2 (a2 - a1)).
  const double k = 1.5, a1 = 0.02, r1 = 0.01, a2 = 0.05, r2 = 0.005;
  const Vec3 origin(0.1, 0.2, 0.3);
  const Vec3 v = Vec3(1, 2, -2).normalized();
  const Vec3 across = v.cross(Vec3::UnitX()).normalized();
  const std::vector<Vec3> two = {origin + a1 * v + r1 * across, origin + a2 * v - r2 * across};
  const double t = (a1 + a2) / 2 + k * k * (r2 * r2 - r1 * r1) / (2 * (a2 - a1));
  const AblationZone z = fitAblationZone(two, origin, v, k);
  EXPECT_NEAR(z.depth, t, 1e-12);
  EXPECT_NEAR(z.radius, std::sqrt((t - a1) * (t - a1) / (k * k) + r1 * r1), 1e-12);
}

TEST(PlanningCostTerms, AblationMatchesGoldenSection) {
  std::mt19937 random(31);
  std::uniform_real_distribution<double> unit(-1, 1);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<Vec3> points;
    const Vec3 centre(0.01 * unit(random), 0.01 * unit(random), -0.05 + 0.01 * unit(random));
    for (int i = 0; i < 40; ++i)
      points.push_back(centre + 0.01 * Vec3(unit(random), unit(random), unit(random)));
    const Vec3 v = Vec3(0.3 * unit(random), 0.3 * unit(random), -1).normalized();
    const double k = 1 + std::abs(unit(random));
    const AblationZone z = fitAblationZone(points, Vec3::Zero(), v, k);
    // Golden section on s(t), convex.
    auto s = [&](double t) { return ablationZoneAt(points, Vec3::Zero(), v, k, t).radius; };
    double lo = 0, hi = 0.1;
    const double g = (std::sqrt(5.0) - 1) / 2;
    for (int i = 0; i < 200; ++i) {
      const double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
      if (s(x1) < s(x2))
        hi = x2;
      else
        lo = x1;
    }
    EXPECT_NEAR(z.radius, s(0.5 * (lo + hi)), 1e-12);
    EXPECT_LE(z.radius, s(0.5 * (lo + hi)) + 1e-15);
    EXPECT_NEAR(z.depth, 0.5 * (lo + hi), 1e-6);
    EXPECT_NEAR(z.radius, s(z.depth), 1e-15);
  }
}

TEST(PlanningCostTerms, VesselBoneAndAblationTerms) {
  PlanningGeometry g = flatScene();
  // A vessel along y, 13 mm from the path's axis, radius 3 mm, a line of its vertices facing the
  // path: its surface 10 mm from the axis. A bone plate 12 mm on the other side.
  g.vessels.push_back(tube(Vec3(0.013, -0.05, -0.03), Vec3(0.013, 0.05, -0.03), 0.003, 32,
                           -Vec3::UnitX(), "/Liver/PortalVein/surface"));
  g.bones.push_back(
      rectangle(Vec3(-0.012, -0.05, -0.05), Vec3(0, 0.1, 0), Vec3(0, 0, 0.04), "/Ribs/surface"));
  PlanningParameters p;
  p.weights = {1, 2, 3, 4};
  const StaticEnvironment env(g, p);
  const PathEvaluation e = env.evaluate(Vec3::Zero(), -Vec3::UnitZ());
  ASSERT_TRUE(e.feasible()) << e.violation->message;
  EXPECT_NEAR(e.settings.depth, kDepth, 1e-4);  // the inflated sphere is nearly symmetric
  EXPECT_NEAR(e.vessel_clearance, 0.010 - p.needle_radius, 1e-12);
  EXPECT_NEAR(e.terms.vessels, 1 - (0.010 - p.needle_radius) / p.vessel_distance, 1e-10);
  EXPECT_NEAR(e.bone_clearance, 0.012 - p.needle_radius, 1e-12);
  EXPECT_NEAR(e.terms.bones, 1 - (0.012 - p.needle_radius) / p.bone_distance, 1e-10);
  EXPECT_NEAR(e.terms.ablation, 1 - env.ablationSetVolume() / e.ablation.volume, 1e-15);
  EXPECT_GT(e.terms.ablation, 0.3);  // k = 1.5 on a sphere: about 1 - 1/k
  EXPECT_LT(e.terms.ablation, 0.35);
  // f4: the depth over the deepest path allowed.
  EXPECT_NEAR(e.terms.depth, e.settings.depth / p.max_depth, 1e-15);
  EXPECT_NEAR(e.f(),
              (e.terms.vessels + 2 * e.terms.bones + 3 * e.terms.ablation + 4 * e.terms.depth) / 10,
              1e-15);
  EXPECT_EQ(depthCost(0.2, 0.15), 1);  // clamped
  EXPECT_DOUBLE_EQ(depthCost(0.03, 0.15), 0.2);
  // Farther than the reach: no cost.
  PlanningParameters near = p;
  near.vessel_distance = 0.005;
  near.bone_distance = 0.005;
  const PathEvaluation far = StaticEnvironment(g, near).evaluate(Vec3::Zero(), -Vec3::UnitZ());
  EXPECT_EQ(far.terms.vessels, 0);
  EXPECT_EQ(far.terms.bones, 0);
  EXPECT_EQ(far.vessel_clearance, kInfinity);
  // The centre of the target and its volumes.
  EXPECT_NEAR((env.targetCentre() - Vec3(0, 0, -kDepth)).norm(), 0, 1e-12);
  EXPECT_NEAR(env.ablationSetVolume(), 4.0 / 3 * std::numbers::pi * std::pow(0.015, 3),
              0.01 * env.ablationSetVolume());
  EXPECT_NEAR(env.plannedDepth(Vec3::Zero(), -Vec3::UnitZ()), e.settings.depth, 1e-15);
}

TEST(PlanningCostTerms, StrictConstraints) {
  PlanningGeometry g = flatScene();
  g.vessels.push_back(tube(Vec3(0.013, -0.05, -0.03), Vec3(0.013, 0.05, -0.03), 0.003, 32,
                           -Vec3::UnitX(), "/Liver/PortalVein/surface"));
  g.bones.push_back(
      rectangle(Vec3(-0.012, -0.05, -0.05), Vec3(0, 0.1, 0), Vec3(0, 0, 0.04), "/Ribs/surface"));
  const PlanningParameters p;
  const StaticEnvironment env(g, p);
  const Vec3 c = env.targetCentre();
  auto towards = [&](const Vec3& entry) { return env.evaluate(entry, c - entry); };

  const PathEvaluation ok = towards(Vec3::Zero());
  EXPECT_TRUE(ok.feasible());
  EXPECT_LT(ok.f(), 1);

  auto expectViolation = [](const PathEvaluation& e, StrictConstraint constraint,
                            const std::string& text) {
    ASSERT_FALSE(e.feasible());
    EXPECT_EQ(e.violation->constraint, constraint) << e.violation->message;
    EXPECT_NE(e.violation->message.find(text), std::string::npos) << e.violation->message;
    EXPECT_EQ(e.f(), 1);
    EXPECT_EQ(e.terms.vessels, 1);
  };
  // Through the vessel's axis at mid-depth, and through the bone plate.
  const PathEvaluation vessel = towards(Vec3(0.026, 0, 0));
  expectViolation(vessel, StrictConstraint::kVesselClearance,
                  "crosses a vessel (/Liver/PortalVein/surface) at (");
  EXPECT_TRUE(vessel.violation->crossed);
  EXPECT_EQ(vessel.violation->tally, "cross a vessel (/Liver/PortalVein/surface)");
  // Its first wall: 3 mm before the axis along the path (to the 32-gon's accuracy).
  const Vec3 along = (c - Vec3(0.026, 0, 0)).normalized();
  EXPECT_NEAR(vessel.violation->where.x(), 0.013 - 0.003 * along.x(), 5e-5);
  const PathEvaluation bone = towards(Vec3(-0.026, 0, 0));
  expectViolation(bone, StrictConstraint::kBoneClearance, "crosses a bone (/Ribs/surface)");
  EXPECT_EQ(bone.violation->obstacle, "/Ribs/surface");
  // Missing the target: 30° off.
  expectViolation(env.evaluate(Vec3::Zero(), Vec3(0.5, 0, -std::sqrt(0.75))),
                  StrictConstraint::kTipInTarget, "is outside the target");
  // Too steep: 63° from the normal.
  const PathEvaluation steep = towards(Vec3(0.12, 0, 0));
  expectViolation(steep, StrictConstraint::kIncidence, "from the skin's inward normal");
  EXPECT_NEAR(steep.violation->value, std::atan(2.0), 1e-6);
  // Too deep.
  PlanningParameters shallow = p;
  shallow.max_depth = 0.05;
  expectViolation(StaticEnvironment(g, shallow).evaluate(Vec3::Zero(), -Vec3::UnitZ()),
                  StrictConstraint::kMaxDepth, "more than the 50.0 mm the needle reaches");

  // Near a vessel without crossing it: 0.3 mm from the axis.
  PlanningGeometry close = flatScene();
  close.vessels.push_back(tube(Vec3(0.0033, -0.05, -0.03), Vec3(0.0033, 0.05, -0.03), 0.003, 32,
                               -Vec3::UnitX(), "/Liver/HepaticVeins/surface"));
  const PathEvaluation grazing = StaticEnvironment(close, p).evaluate(Vec3::Zero(), -Vec3::UnitZ());
  expectViolation(grazing, StrictConstraint::kVesselClearance,
                  "passes 0.30 mm from a vessel (/Liver/HepaticVeins/surface)");
  EXPECT_FALSE(grazing.violation->crossed);
  EXPECT_NEAR(grazing.violation->value, 0.0003, 1e-12);
  EXPECT_EQ(grazing.violation->tally.rfind("pass within 0.6", 0), 0u) << grazing.violation->tally;
  EXPECT_NE(grazing.violation->tally.find(" mm of a vessel (/Liver/HepaticVeins/surface)"),
            std::string::npos);

  // An organ across the path; a second sheet of skin under the entry.
  PlanningGeometry organ = flatScene();
  organ.organs.push_back(uvSphere(Vec3(0, 0, -0.02), 0.005, Vec3::UnitZ(), 8, 16, Vec3::UnitX(),
                                  "/Gallbladder/surface"));
  expectViolation(StaticEnvironment(organ, p).evaluate(Vec3::Zero(), -Vec3::UnitZ()),
                  StrictConstraint::kOrganClearance, "crosses an organ (/Gallbladder/surface)");
  PlanningGeometry fold = flatScene();
  const TriangleSurface patch = gridSkin(0.01, 2, -0.02);
  const Index offset = Index(fold.skin.points.size());
  for (const Vec3& q : patch.points) fold.skin.points.push_back(q);
  for (const Triangle& t : patch.triangles)
    fold.skin.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  const PathEvaluation again = StaticEnvironment(fold, p).evaluate(Vec3::Zero(), -Vec3::UnitZ());
  expectViolation(again, StrictConstraint::kSkinCrossing, "comes out through the skin");
  EXPECT_NEAR(again.violation->where.z(), -0.02, 1e-12);
}

TEST(PlanningCostTerms, SkinNormalPointsAwayFromTheTarget) {
  // A flat skin either way up: +z, the target being below.
  for (bool up : {true, false}) {
    PlanningGeometry g = flatScene();
    g.skin = gridSkin(0.15, 30, 0, up);
    const StaticEnvironment env(g, PlanningParameters{});
    for (const Vec3& x : {Vec3(0.01, 0.02, 0), Vec3(-0.1, 0.05, 0), Vec3(0.149, -0.149, 0)}) {
      EXPECT_NEAR((env.skinNormal(x) - Vec3::UnitZ()).norm(), 0, 1e-12) << up;
      EXPECT_NEAR((env.projectOnSkin(x + Vec3(0, 0, 0.01)) - x).norm(), 0, 1e-12);
    }
  }
  // An open half cylinder around the target (around y, radius 0.1), its triangles' orientation
  // scrambled: radial outward normals, to the polygon's accuracy.
  PlanningGeometry g;
  g.target = uvSphere(Vec3::Zero(), 0.01, Vec3::UnitZ(), 8, 16, Vec3::UnitX(), "t");
  const int around = 40, along = 10;
  for (int j = 0; j <= along; ++j)
    for (int i = 0; i <= around; ++i) {
      const double phi = std::numbers::pi * i / around;
      g.skin.points.push_back(
          Vec3(0.1 * std::cos(phi), -0.1 + 0.2 * j / along, 0.1 * std::sin(phi)));
    }
  std::mt19937 random(3);
  for (int j = 0; j < along; ++j)
    for (int i = 0; i < around; ++i) {
      const Index a = Index(j * (around + 1) + i), b = a + 1, c = a + around + 2,
                  d = a + around + 1;
      for (Triangle t : {Triangle{a, b, c}, Triangle{a, c, d}}) {
        if (random() % 2) std::swap(t[1], t[2]);
        g.skin.triangles.push_back(t);
      }
    }
  const StaticEnvironment env(g, PlanningParameters{});
  for (double phi : {0.3, 1.0, 1.5708, 2.5}) {
    const Vec3 radial(std::cos(phi), 0, std::sin(phi));
    const Vec3 on = env.projectOnSkin(0.1 * radial + Vec3(0, 0.03, 0));
    EXPECT_GT(env.skinNormal(on).dot(radial), 0.999) << phi;
  }
}

TEST(PlanningCostTerms, ProximityAndAblationCostsStayInTheUnitInterval) {
  EXPECT_EQ(proximityCost(0, 0.02), 1);
  EXPECT_EQ(proximityCost(0.01, 0.02), 0.5);
  EXPECT_EQ(proximityCost(0.03, 0.02), 0);
  EXPECT_EQ(proximityCost(kInfinity, 0.02), 0);
  EXPECT_EQ(ablationCost(1, 2), 0.5);
  EXPECT_EQ(ablationCost(1, 0), 1);
  EXPECT_EQ(ablationCost(2, 1), 0);  // cannot happen for a zone containing the points
}

}  // namespace
}  // namespace haystack::planning
