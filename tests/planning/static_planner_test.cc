#include "plugins/planning/static_planner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <iostream>
#include <numbers>
#include <queue>

#include "tests/planning/planning_shapes.h"

namespace haystack::planning {
namespace {

using testing::annulus;
using testing::ellipsoid;
using testing::gridSkin;
using testing::tube;
using testing::uvSphere;

constexpr double kDepth = 0.06;  // m: the target's centre below the flat skin

TriangleSurface targetSphere() {
  return uvSphere(Vec3(0, 0, -kDepth), 0.01, Vec3::UnitZ(), 32, 64, Vec3::UnitX(),
                  "/Liver/Tumour/surface");
}

TEST(PlanningStaticPlanner, ZoneIsTheConeThroughTheHoleOfABonePlate) {
  // A flat skin (2 mm squares), the target's centre at depth D, a bone plate at depth h with a
  // round hole of radius a on the target's axis. The path from P = (ρ, 0) to C crosses the plate's
  // plane at ρ (D - h) / D; the rim point nearest the line is the one in the line's plane, at
  // (a - ρ (D - h) / D) · D / |P - C| from it. Feasible iff that is at least the needle's radius
  // (and the path is within max_incidence of the normal, ρ <= D tan(max_incidence)).
  const double h = 0.03, a = 0.015;
  PlanningGeometry g;
  g.skin = gridSkin(0.08, 80);
  g.target = targetSphere();
  g.bones.push_back(annulus(0, 0, -h, a, 0.09, 256, 16, "/Ribs/surface"));
  const PlanningParameters p;
  const StaticEnvironment env(g, p);
  const double r = p.needle_radius, d = kDepth;
  auto clearance = [&](double rho) { return (a - rho * (d - h) / d) * d / std::hypot(rho, d) - r; };
  double lo = 0, hi = 0.05;  // the boundary radius ρ*: clearance(ρ*) = 0, decreasing in ρ
  for (int i = 0; i < 100; ++i) (clearance(0.5 * (lo + hi)) > 0 ? lo : hi) = 0.5 * (lo + hi);
  const double boundary = 0.5 * (lo + hi);
  const double steepest = d * std::tan(p.max_incidence);
  ASSERT_GT(boundary, 0.02);
  ASSERT_LT(boundary, 0.035);

  StaticPlannerOptions options;
  const InsertionZone zone = computeInsertionZone(env, options);
  EXPECT_EQ(zone.samples.size(), g.skin.points.size());  // every vertex is within reach
  double max_feasible = 0, min_blocked = kInfinity;
  int checked = 0;
  for (const ZoneSample& s : zone.samples) {
    const double rho = std::hypot(s.point.x(), s.point.y());
    if (s.feasible()) max_feasible = std::max(max_feasible, rho);
    if (!s.feasible() && s.violation->constraint == StrictConstraint::kBoneClearance)
      min_blocked = std::min(min_blocked, rho);
    // Away from the boundaries (0.1 mm: the polygons), every status is the analytic one.
    if (rho < boundary - 1e-4) {
      EXPECT_TRUE(s.feasible()) << rho << ": " << s.violation->message;
      ++checked;
    } else if (rho > boundary + 1e-4 && rho < steepest - 1e-4) {
      ASSERT_FALSE(s.feasible()) << rho;
      EXPECT_EQ(s.violation->constraint, StrictConstraint::kBoneClearance) << rho;
      EXPECT_EQ(s.violation->obstacle, "/Ribs/surface");
      ++checked;
    } else if (rho > steepest + 1e-4) {
      ASSERT_FALSE(s.feasible()) << rho;
      EXPECT_EQ(s.violation->constraint, StrictConstraint::kIncidence) << rho;
    }
  }
  EXPECT_GT(checked, 5000);
  // The boundary radius within one cell of the discretisation (2 mm here).
  EXPECT_LE(max_feasible, boundary);
  EXPECT_GT(max_feasible, boundary - 0.002);
  EXPECT_GE(min_blocked, boundary);
  EXPECT_LT(min_blocked, boundary + 0.002);
  // The tally: every infeasible sample counted once, the bones first (the most).
  int removed = 0;
  for (const ConstraintTally& t : zone.removed) removed += t.samples;
  EXPECT_EQ(removed, int(zone.samples.size()) - zone.feasible);
  ASSERT_FALSE(zone.removed.empty());
  EXPECT_EQ(zone.removed.front().constraint, StrictConstraint::kBoneClearance);
  // The disc's area over a sample's: about π ρ*² / (2 mm)².
  EXPECT_NEAR(zone.feasible, std::numbers::pi * boundary * boundary / 4e-6, 0.05 * zone.feasible);
}

TEST(PlanningStaticPlanner, SubdividesTheSkinToTheSpacing) {
  PlanningGeometry g;
  g.skin = gridSkin(0.07, 7);  // 20 mm squares
  g.target = targetSphere();
  const StaticEnvironment env(g, PlanningParameters{});
  StaticPlannerOptions options;
  options.spacing = 0.003;
  const InsertionZone zone = computeInsertionZone(env, options);
  double longest = 0;
  for (Index i = 0; i < zone.samples.size(); ++i) {
    EXPECT_NEAR(zone.samples[i].point.z(), 0, 1e-15);  // on the skin
    for (Index j : zone.neighboursOf(i)) {
      longest = std::max(longest, (zone.samples[i].point - zone.samples[j].point).norm());
      // Symmetric adjacency.
      const auto back = zone.neighboursOf(j);
      EXPECT_NE(std::find(back.begin(), back.end(), i), back.end());
    }
  }
  EXPECT_LE(longest, 0.003);
  EXPECT_GT(longest, 0.0015);
  EXPECT_GT(zone.samples.size(), 0.14 * 0.14 / (0.003 * 0.003));
  // All feasible: no obstacle, the whole skin within 60° of the target (0.07 √2 < 0.06 tan 60°).
  EXPECT_EQ(zone.feasible, int(zone.samples.size()));
}

TEST(PlanningStaticPlanner, EmptyZoneSaysWhichConstraintsEmptiedIt) {
  PlanningGeometry g;
  g.skin = gridSkin(0.08, 40);
  g.target = targetSphere();
  // A hole narrower than the needle: the axis passes within the needle's radius of the rim.
  g.bones.push_back(annulus(0, 0, -0.03, 0.0005, 0.09, 64, 8, "/Ribs/surface"));
  const StaticEnvironment env(g, PlanningParameters{});
  StaticPlannerOptions options;
  options.spacing = 0.006;  // the skin's squares are 4 mm: no subdivision
  try {
    computeInsertionZone(env, options);
    FAIL() << "no error";
  } catch (const PlanningError& e) {
    const std::string m = e.what();
    std::cout << "PlanningError: " << m << "\n";
    EXPECT_EQ(m.rfind("the insertion zone is empty: of 1,681 skin points within reach, ", 0), 0u)
        << m;
    EXPECT_NE(m.find(" paths cross a bone (/Ribs/surface)"), std::string::npos) << m;
    EXPECT_NE(m.find(" within 0.6"), std::string::npos) << m;
    EXPECT_NE(m.find(" mm of a bone (/Ribs/surface)"), std::string::npos) << m;
    EXPECT_NE(m.find(" enter more than 60.0° from the skin's normal"), std::string::npos) << m;
  }
}

/// A hand-made zone: an n x n grid (unit spacing, 4-neighbours) with the costs f(x, y).
InsertionZone gridZone(int n, const std::function<double(double, double)>& f) {
  InsertionZone zone;
  zone.neighbour_start.push_back(0);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      ZoneSample s;
      s.point = Vec3(i, j, 0);
      s.terms.total = f(i, j);
      zone.samples.push_back(s);
      const int di[4] = {-1, 1, 0, 0}, dj[4] = {0, 0, -1, 1};
      for (int k = 0; k < 4; ++k) {
        const int x = i + di[k], y = j + dj[k];
        if (x >= 0 && y >= 0 && x < n && y < n) zone.neighbours.push_back(Index(y * n + x));
      }
      zone.neighbour_start.push_back(Index(zone.neighbours.size()));
    }
  zone.feasible = n * n;
  return zone;
}

/// The flat skin z = 0, for the selection's projection.
class FlatSpace : public PlanningSpace {
 public:
  Vec3 projectOnSkin(const Vec3& p) const override { return Vec3(p.x(), p.y(), 0); }
  Vec3 skinNormal(const Vec3&) const override { return Vec3::UnitZ(); }
  double plannedDepth(const Vec3&, const Vec3&) const override { return 0; }
};

/// The components of {f <= threshold} with at least min_size samples, by breadth-first search.
int countComponents(const InsertionZone& zone, double threshold, int min_size) {
  std::vector<char> seen(zone.samples.size(), 0);
  int count = 0;
  for (Index s = 0; s < zone.samples.size(); ++s) {
    if (seen[s] || zone.samples[s].terms.total > threshold) continue;
    int size = 0;
    std::queue<Index> q;
    q.push(s);
    seen[s] = 1;
    while (!q.empty()) {
      const Index x = q.front();
      q.pop();
      ++size;
      for (Index y : zone.neighboursOf(x))
        if (!seen[y] && zone.samples[y].terms.total <= threshold) {
          seen[y] = 1;
          q.push(y);
        }
    }
    if (size >= min_size) ++count;
  }
  return count;
}

/// A landscape with wells of depths `depths` (f_min of each) at `centres`.
std::function<double(double, double)> wells(std::vector<Vec3> centres, std::vector<double> minima) {
  return [=](double x, double y) {
    double f = 1;
    for (std::size_t k = 0; k < centres.size(); ++k) {
      const double r2 = (Vec3(x, y, 0) - centres[k]).squaredNorm();
      f = std::min(f, 1 - (1 - minima[k]) * std::exp(-r2 / 30.0));
    }
    return f;
  };
}

void expectRule(const InsertionZone& zone, const ComponentSelection& sel,
                const StaticPlannerOptions& options, int expected) {
  ASSERT_EQ(int(sel.components.size()), expected);
  // The selected set is {f <= f_min + ε1}, at most 25% of the zone.
  int below = 0;
  for (const ZoneSample& s : zone.samples) below += s.terms.total <= sel.f_min + sel.epsilon1;
  EXPECT_EQ(below, sel.selected);
  EXPECT_LE(sel.selected, options.max_region_fraction * double(zone.samples.size()));
  EXPECT_EQ(countComponents(zone, sel.f_min + sel.epsilon1, sel.min_size), expected);
  // ε1 is the smallest that gives this count: the next smaller threshold gives fewer.
  double previous = -kInfinity;
  for (const ZoneSample& s : zone.samples)
    if (s.terms.total < sel.f_min + sel.epsilon1) previous = std::max(previous, s.terms.total);
  if (previous > -kInfinity) {
    EXPECT_LT(countComponents(zone, previous, sel.min_size), expected);
  }
  // No larger count up to max_components within the region.
  std::vector<double> fs;
  for (const ZoneSample& s : zone.samples) fs.push_back(s.terms.total);
  std::sort(fs.begin(), fs.end());
  const std::size_t region = std::size_t(options.max_region_fraction * double(fs.size()));
  for (std::size_t k = 0; k < region; k += 5) {
    const int c = countComponents(zone, fs[k], sel.min_size);
    if (c <= options.max_components) {
      EXPECT_LE(c, expected) << k;
    }
  }
  // Each component: its samples connected under the threshold, its best sample, barycentre.
  for (const ZoneComponent& c : sel.components) {
    EXPECT_GE(int(c.samples.size()), sel.min_size);
    Vec3 mean = Vec3::Zero();
    double best = kInfinity;
    for (Index s : c.samples) {
      mean += zone.samples[s].point;
      best = std::min(best, zone.samples[s].terms.total);
    }
    mean /= double(c.samples.size());
    EXPECT_NEAR((mean - c.barycentre).norm(), 0, 1e-12);
    EXPECT_EQ(best, c.best_f);
    EXPECT_EQ(zone.samples[c.best_sample].terms.total, c.best_f);
  }
  for (std::size_t k = 1; k < sel.components.size(); ++k)
    EXPECT_LE(sel.components[k - 1].best_f, sel.components[k].best_f);
}

TEST(PlanningStaticPlanner, ComponentsFollowTheBasins) {
  const FlatSpace space;
  const StaticPlannerOptions options;
  // Two separated basins: two components, one around each minimum.
  {
    const InsertionZone zone = gridZone(41, wells({Vec3(10, 20, 0), Vec3(30, 20, 0)}, {0.1, 0.15}));
    const ComponentSelection sel = selectComponents(zone, space, options);
    expectRule(zone, sel, options, 2);
    EXPECT_NEAR((sel.components[0].start - Vec3(10, 20, 0)).norm(), 0, 1.0);
    EXPECT_NEAR((sel.components[1].start - Vec3(30, 20, 0)).norm(), 0, 1.0);
    EXPECT_NEAR(sel.components[0].best_f, 0.1, 1e-12);
  }
  // One basin: one small component around the minimum.
  {
    const InsertionZone zone = gridZone(41, wells({Vec3(17, 23, 0)}, {0.2}));
    const ComponentSelection sel = selectComponents(zone, space, options);
    expectRule(zone, sel, options, 1);
    EXPECT_LT(int(sel.components[0].samples.size()), 2 * sel.min_size);
    EXPECT_EQ(zone.samples[sel.components[0].best_sample].point, Vec3(17, 23, 0));
  }
  // Seven basins: the five deepest.
  {
    std::vector<Vec3> centres;
    std::vector<double> minima;
    for (int k = 0; k < 7; ++k) {
      centres.push_back(Vec3(8 + 12 * (k % 4), 10 + 20 * (k / 4), 0));
      minima.push_back(0.1 + 0.02 * k);
    }
    const InsertionZone zone = gridZone(50, wells(centres, minima));
    const ComponentSelection sel = selectComponents(zone, space, options);
    expectRule(zone, sel, options, 5);
    for (int k = 0; k < 5; ++k)
      EXPECT_NEAR(sel.components[std::size_t(k)].best_f, minima[std::size_t(k)], 1e-12);
  }
}

TEST(PlanningStaticPlanner, OptimumAlongTheTumoursLongAxis) {
  // Only f3: the smallest ablation of an elongated target is along its long axis (tilted 30° in
  // the x-z plane), through its centre; the entry is where that line meets the skin.
  const double tilt = std::numbers::pi / 6;
  const Vec3 axis(std::sin(tilt), 0, -std::cos(tilt));
  Mat3 frame;
  frame.col(0) = Vec3::UnitY();
  frame.col(1) = axis.cross(Vec3::UnitY());
  frame.col(2) = axis;
  PlanningGeometry g;
  g.skin = gridSkin(0.12, 60);
  g.target =
      ellipsoid(Vec3(0, 0, -kDepth), frame, Vec3(0.005, 0.005, 0.012), 3, "/Liver/Tumour/surface");
  PlanningParameters p;
  p.weights = {0, 0, 1};
  p.ablation_margin = 0.002;
  const StaticEnvironment env(g, p);
  const StaticPlan plan = planStatic(env);
  const ComponentOptimum& best = plan.bestOptimum();
  ASSERT_TRUE(best.optimum.feasible());
  const InsertionSettings& s = best.optimum.settings;
  EXPECT_LT(std::acos(std::min(1.0, s.direction.dot(axis))), 0.5 * std::numbers::pi / 180);
  const Vec3 c = env.targetCentre();
  EXPECT_LT(((c - s.entry) - (c - s.entry).dot(s.direction) * s.direction).norm(), 2e-4);
  const Vec3 entry = c - kDepth / std::cos(tilt) * axis;
  EXPECT_LT((s.entry - entry).norm(), 5e-4);
  const double known = env.evaluate(entry, axis).f();
  std::cout << "long axis: " << plan.optima.size() << " optima, direction "
            << std::acos(std::min(1.0, s.direction.dot(axis))) * 180 / std::numbers::pi
            << " deg off the axis, entry " << (s.entry - entry).norm() * 1e3 << " mm off, f "
            << best.optimum.f() << " (on the axis " << known << ")\n";
  EXPECT_NEAR(best.optimum.f(), known, 1e-4);
  for (const ZoneSample& z : plan.zone.samples)
    if (z.feasible()) {
      EXPECT_LE(best.optimum.f(), z.terms.total + 1e-12);
    }
}

TEST(PlanningStaticPlanner, OptimumMovesAwayFromAVessel) {
  // An upright elongated target (f3 wants vertical paths) and a vessel on its +x side (f1 wants
  // the path away from it): the optimum tilts to -x, better than every sample of the cost map
  // and than Nelder–Mead's start.
  PlanningGeometry g;
  g.skin = gridSkin(0.12, 40);
  g.target = ellipsoid(Vec3(0, 0, -kDepth), Mat3::Identity(), Vec3(0.005, 0.005, 0.012), 3,
                       "/Liver/Tumour/surface");
  PlanningParameters p;
  p.vessel_distance = 0.03;
  // f1 against f3 only: f4 (depth) would pull every path back to the shortest, straight down.
  p.weights = {1, 1, 1, 0};
  const StaticEnvironment without(g, p);
  g.vessels.push_back(tube(Vec3(0.012, -0.1, -0.035), Vec3(0.012, 0.1, -0.035), 0.003, 32,
                           -Vec3::UnitX(), "/Liver/PortalVein/surface"));
  const StaticEnvironment env(g, p);
  const auto t0 = std::chrono::steady_clock::now();
  const StaticPlan plan = planStatic(env);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const ComponentOptimum& best = plan.bestOptimum();
  ASSERT_TRUE(best.optimum.feasible());
  for (const ZoneSample& z : plan.zone.samples)
    if (z.feasible()) {
      EXPECT_LE(best.optimum.f(), z.terms.total + 1e-12);
    }
  for (const ComponentOptimum& o : plan.optima) {
    EXPECT_LE(o.optimum.f(), o.initial.f());
    EXPECT_GT(o.evaluations, 10);
  }
  EXPECT_LT(best.optimum.f(), best.initial.f() - 1e-3);
  // Away from the vessel: the entry on the -x side, the clearance larger than straight down's.
  EXPECT_LT(best.optimum.settings.entry.x(), -0.005);
  const PathEvaluation down = env.evaluate(Vec3::Zero(), -Vec3::UnitZ());
  EXPECT_GT(best.optimum.vessel_clearance, down.vessel_clearance + 0.003);
  // Without the vessel the optimum is straight down, along the long axis.
  const StaticPlan free = planStatic(without);
  EXPECT_GT(free.bestSettings().direction.dot(-Vec3::UnitZ()), std::cos(0.01));
  std::cout << "vessel scene: " << plan.zone.samples.size() << " samples, " << plan.zone.feasible
            << " feasible, " << plan.selection.components.size() << " components, "
            << plan.evaluations << " evaluations, f " << best.initial.f() << " -> "
            << best.optimum.f() << ", " << seconds * 1e3 << " ms\n";
}

TEST(PlanningStaticPlanner, PlansOnDatasetDS1) {
  const PlanningGeometry g = testing::ds1Geometry();
  const PlanningParameters p;
  const auto t0 = std::chrono::steady_clock::now();
  const StaticEnvironment env(g, p);
  const double setup = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const StaticPlan plan = planStatic(env);
  ASSERT_GT(plan.zone.feasible, 0);
  ASSERT_FALSE(plan.optima.empty());
  const ComponentOptimum& best = plan.bestOptimum();
  ASSERT_TRUE(best.optimum.feasible());
  const InsertionSettings& s = best.optimum.settings;
  const Vec3 tip = s.entry + s.depth * s.direction;
  EXPECT_TRUE(env.targetIndex().contains(tip));
  EXPECT_NEAR(env.targetIndex().windingNumber(tip), 1, 1e-6);
  EXPECT_LE(s.depth, p.max_depth);
  EXPECT_NEAR((env.projectOnSkin(s.entry) - s.entry).norm(), 0, 1e-9);
  // Clear of the ribs and the vessels by more than the needle's radius.
  const double ribs = env.boneIndexes()[0].segmentDistance(s.entry, tip).distance;
  EXPECT_GT(ribs, p.needle_radius);
  for (const SurfaceIndex& v : env.vesselIndexes())
    EXPECT_GT(v.segmentDistance(s.entry, tip).distance, p.needle_radius);
  EXPECT_LT(best.optimum.f(), 1);
  for (const ZoneSample& z : plan.zone.samples)
    if (z.feasible()) {
      EXPECT_LE(best.optimum.f(), z.terms.total + 1e-9);
    }
  EXPECT_GE(plan.selection.components.size(), 1u);
  EXPECT_LE(plan.selection.components.size(), 5u);
  EXPECT_LT(plan.cpu_seconds,
            2.0 * testing::kSlowdown);  // processor time; the figures are printed below

  const double incidence = std::acos(-s.direction.dot(env.skinNormal(s.entry)));
  std::cout << "DS1: environment " << setup * 1e3 << " ms; zone " << plan.zone.samples.size()
            << " samples within reach, " << plan.zone.feasible << " feasible ("
            << plan.zone.seconds * 1e3 << " ms); removed:";
  for (const ConstraintTally& t : plan.zone.removed)
    std::cout << " " << t.samples << " " << t.tally << ";";
  std::cout << "\nDS1: cost map and components " << plan.selection.seconds * 1e3 << " ms, f_min "
            << plan.selection.f_min << ", eps1 " << plan.selection.epsilon1 << ", "
            << plan.selection.selected << " samples selected, " << plan.selection.components.size()
            << " components (min size " << plan.selection.min_size << ")\n";
  for (std::size_t k = 0; k < plan.optima.size(); ++k) {
    const ComponentOptimum& o = plan.optima[k];
    std::cout << "DS1: component " << k << " (" << plan.selection.components[k].samples.size()
              << " samples): f " << o.initial.f() << " -> " << o.optimum.f() << " (f1 "
              << o.optimum.terms.vessels << ", f2 " << o.optimum.terms.bones << ", f3 "
              << o.optimum.terms.ablation << "), " << o.evaluations << " evaluations, "
              << o.stop_reason << (o.from_best_sample ? ", from the best sample" : "") << "\n";
  }
  std::cout << "DS1: IS_Sopt entry (" << s.entry.transpose() * 1e3 << ") mm, direction ("
            << s.direction.transpose() << "), depth " << s.depth * 1e3 << " mm, incidence "
            << incidence * 180 / std::numbers::pi << " deg, rib clearance "
            << (ribs - p.needle_radius) * 1e3 << " mm, vessel clearance "
            << best.optimum.vessel_clearance * 1e3 << " mm; phase 3 "
            << plan.optimisation_seconds * 1e3 << " ms; plan " << plan.seconds * 1e3 << " ms wall, "
            << plan.cpu_seconds * 1e3 << " ms processor\n";
}

}  // namespace
}  // namespace haystack::planning
