#include "plugins/planning/surface_queries.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <iostream>
#include <random>

#include "components/controller/obstacle_geometry.h"
#include "tests/planning/planning_shapes.h"

namespace haystack::planning {
namespace {

using components::closestPointOnTriangle;
using components::closestSegmentTriangle;
using testing::ellipsoid;
using testing::rectangle;
using testing::reversed;
using testing::triangleSoup;

Vec3 randomPoint(std::mt19937& random, double lo, double hi) {
  std::uniform_real_distribution<double> d(lo, hi);
  return Vec3(d(random), d(random), d(random));
}

double bruteClosest(const TriangleSurface& s, const Vec3& x) {
  double best = kInfinity;
  for (const Triangle& t : s.triangles)
    best = std::min(
        best,
        (closestPointOnTriangle(x, s.points[t[0]], s.points[t[1]], s.points[t[2]]) - x).norm());
  return best;
}

double bruteSegment(const TriangleSurface& s, const Vec3& a, const Vec3& b) {
  double best = kInfinity;
  for (const Triangle& t : s.triangles)
    best = std::min(
        best,
        closestSegmentTriangle(a, b, s.points[t[0]], s.points[t[1]], s.points[t[2]]).distance);
  return best;
}

TEST(PlanningSurfaceIndex, ClosestPointMatchesBruteForce) {
  const TriangleSurface soup = triangleSoup(2000, 0.05, 7);
  const SurfaceIndex index(soup);
  std::mt19937 random(11);
  for (int q = 0; q < 500; ++q) {
    const Vec3 x = randomPoint(random, -0.2, 1.2);
    const SurfacePoint p = index.closestPoint(x);
    ASSERT_TRUE(p.found());
    EXPECT_NEAR(p.distance, bruteClosest(soup, x), 1e-12);
    // The point is on the triangle it names, at the distance it gives.
    const Triangle& t = soup.triangles[p.triangle];
    const Vec3 on =
        closestPointOnTriangle(x, soup.points[t[0]], soup.points[t[1]], soup.points[t[2]]);
    EXPECT_NEAR((on - p.point).norm(), 0, 1e-12);
    EXPECT_NEAR((x - p.point).norm(), p.distance, 1e-12);
    EXPECT_NEAR(p.normal.norm(), 1, 1e-12);
    // A bound under the distance finds nothing; one over it finds the same point.
    EXPECT_FALSE(index.closestPoint(x, 0.5 * p.distance).found());
    EXPECT_NEAR(index.closestPoint(x, 1.01 * p.distance + 1e-12).distance, p.distance, 1e-12);
  }
}

TEST(PlanningSurfaceIndex, SegmentDistanceMatchesBruteForce) {
  const TriangleSurface soup = triangleSoup(2000, 0.05, 3);
  const SurfaceIndex index(soup);
  std::mt19937 random(5);
  int crossing = 0;
  for (int q = 0; q < 500; ++q) {
    const Vec3 a = randomPoint(random, -0.2, 1.2);
    const Vec3 b = a + randomPoint(random, -0.3, 0.3);
    const SegmentSurfaceDistance d = index.segmentDistance(a, b);
    ASSERT_TRUE(d.found());
    const double brute = bruteSegment(soup, a, b);
    EXPECT_NEAR(d.distance, brute, 1e-12);
    EXPECT_NEAR((d.on_segment - (a + d.segment_parameter * (b - a))).norm(), 0, 1e-12);
    EXPECT_NEAR((d.on_segment - d.on_surface).norm(), d.distance, 1e-12);
    if (brute == 0) ++crossing;
    if (brute > 0) {
      EXPECT_FALSE(index.segmentDistance(a, b, 0.5 * brute).found());
    }
    EXPECT_NEAR(index.segmentDistance(a, b, 1.01 * brute + 1e-12).distance, brute, 1e-12);
  }
  EXPECT_GT(crossing, 10);  // the sample has crossings as well as near misses
}

TEST(PlanningSurfaceIndex, ContactsMatchBruteForce) {
  const TriangleSurface soup = triangleSoup(1000, 0.05, 13);
  const SurfaceIndex index(soup);
  std::mt19937 random(17);
  int met = 0;
  for (double margin : {0.0, 0.02}) {
    for (int q = 0; q < 400; ++q) {
      const Vec3 a = randomPoint(random, -0.2, 1.2);
      const Vec3 b = a + randomPoint(random, -0.4, 0.4);
      bool any = false;
      double first = kInfinity;
      for (const Triangle& t : soup.triangles) {
        const auto c =
            closestSegmentTriangle(a, b, soup.points[t[0]], soup.points[t[1]], soup.points[t[2]]);
        if (c.distance <= margin + components::kTouchTolerance) {
          any = true;
          first = std::min(first, c.segment_parameter);
        }
      }
      EXPECT_EQ(index.segmentMeets(a, b, margin), any);
      const SegmentContact c = index.firstContact(a, b, margin);
      ASSERT_EQ(c.found, any);
      if (!any) continue;
      ++met;
      EXPECT_NEAR(c.segment_parameter, first, 1e-12);
      EXPECT_LE(c.distance, margin + components::kTouchTolerance);
      EXPECT_NEAR((c.point - (a + c.segment_parameter * (b - a))).norm(), 0, 1e-12);
    }
  }
  EXPECT_GT(met, 50);
}

TEST(PlanningSurfaceIndex, MovedIndexAnswersLikeANewOne) {
  const TriangleSurface soup = triangleSoup(1000, 0.05, 19);
  const SurfaceIndex index(soup);
  std::mt19937 random(37);
  for (double amplitude : {0.002, 0.2}) {  // a small deformation, and a scramble
    TriangleSurface moved = soup;
    for (Vec3& p : moved.points) p += randomPoint(random, -amplitude, amplitude);
    const SurfaceIndex refit = index.moved(moved.points);
    EXPECT_TRUE(refit.bounds().contains(moved.points[0]));
    for (int q = 0; q < 200; ++q) {
      const Vec3 a = randomPoint(random, -0.2, 1.2);
      const Vec3 b = a + randomPoint(random, -0.3, 0.3);
      EXPECT_NEAR(refit.closestPoint(a).distance, bruteClosest(moved, a), 1e-12);
      EXPECT_NEAR(refit.segmentDistance(a, b).distance, bruteSegment(moved, a, b), 1e-12);
    }
  }
  EXPECT_THROW(index.moved({Vec3::Zero()}), std::invalid_argument);
}

TEST(PlanningSurfaceIndex, SegmentDistanceExactCases) {
  // The unit square in z = 0.
  const SurfaceIndex square(rectangle(Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY(), "square"));
  // Parallel above it.
  auto d = square.segmentDistance(Vec3(0.2, 0.3, 0.3), Vec3(0.8, 0.6, 0.3));
  EXPECT_NEAR(d.distance, 0.3, 1e-15);
  EXPECT_NEAR(d.on_surface.z(), 0, 1e-15);
  // Through it: distance 0 at the crossing.
  d = square.segmentDistance(Vec3(0.5, 0.25, 1), Vec3(0.5, 0.25, -3));
  EXPECT_EQ(d.distance, 0);
  EXPECT_NEAR(d.segment_parameter, 0.25, 1e-15);
  EXPECT_NEAR((d.on_segment - Vec3(0.5, 0.25, 0)).norm(), 0, 1e-15);
  // Beside an edge, vertical: 1 from the edge x = 1.
  d = square.segmentDistance(Vec3(2, 0.5, 0.4), Vec3(2, 0.5, -0.4));
  EXPECT_NEAR(d.distance, 1, 1e-15);
  EXPECT_NEAR(d.segment_parameter, 0.5, 1e-15);
  // Skew, across the edge x = 1 above its plane: sqrt(0.5² + 1²).
  d = square.segmentDistance(Vec3(1.5, -1, 1), Vec3(1.5, 2, 1));
  EXPECT_NEAR(d.distance, std::sqrt(1.25), 1e-15);
  EXPECT_NEAR(d.on_surface.x(), 1, 1e-15);
  // A polyline: the nearer of its segments, and which one it is.
  const auto p = square.polylineDistance({Vec3(5, 5, 5), Vec3(3, 3, 3), Vec3(0.5, 0.5, 0.2)});
  EXPECT_NEAR(p.distance, 0.2, 1e-15);
  EXPECT_EQ(p.segment, 1u);
  EXPECT_NEAR(p.segment_parameter, 1, 1e-15);
  // First contact from a: of two plates, the nearer one along the segment.
  TriangleSurface two = rectangle(Vec3(0, 0, 0), Vec3::UnitX(), Vec3::UnitY(), "two");
  const TriangleSurface upper = rectangle(Vec3(0, 0, 1), Vec3::UnitX(), Vec3::UnitY(), "upper");
  for (const Vec3& q : upper.points) two.points.push_back(q);
  two.triangles.push_back({4, 5, 6});
  two.triangles.push_back({4, 6, 7});
  const SurfaceIndex plates(two);
  const auto down = plates.firstContact(Vec3(0.5, 0.5, 2), Vec3(0.5, 0.5, -1));
  ASSERT_TRUE(down.found);
  EXPECT_NEAR(down.point.z(), 1, 1e-15);
  const auto up = plates.firstContact(Vec3(0.5, 0.5, -1), Vec3(0.5, 0.5, 2));
  ASSERT_TRUE(up.found);
  EXPECT_NEAR(up.point.z(), 0, 1e-15);
  // Within a margin but not crossing: the closest approach to the first plate met.
  const auto near = plates.firstContact(Vec3(1.05, 0.5, -1), Vec3(1.05, 0.5, 2), 0.1);
  ASSERT_TRUE(near.found);
  EXPECT_NEAR(near.distance, 0.05, 1e-15);
  EXPECT_NEAR(near.point.z(), 0, 1e-15);
  EXPECT_FALSE(plates.segmentMeets(Vec3(1.05, 0.5, -1), Vec3(1.05, 0.5, 2), 0.04));
}

/// A torus around z: radii R (of the tube's centre line) and r, normals outward.
TriangleSurface torus(double big, double small, int around, int across_tube) {
  TriangleSurface s;
  s.name = "torus";
  for (int i = 0; i < around; ++i)
    for (int j = 0; j < across_tube; ++j) {
      const double u = 2 * std::numbers::pi * i / around,
                   v = 2 * std::numbers::pi * j / across_tube;
      s.points.push_back(Vec3((big + small * std::cos(v)) * std::cos(u),
                              (big + small * std::cos(v)) * std::sin(u), small * std::sin(v)));
    }
  auto at = [&](int i, int j) { return Index((i % around) * across_tube + (j % across_tube)); };
  for (int i = 0; i < around; ++i)
    for (int j = 0; j < across_tube; ++j) {
      s.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      s.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return s;
}

TEST(PlanningSurfaceIndex, InsideOutside) {
  const TriangleSurface sphere =
      ellipsoid(Vec3(0.1, -0.2, 0.3), Mat3::Identity(), Vec3(0.05, 0.05, 0.05), 3, "sphere");
  const SurfaceIndex outward(sphere), inward(reversed(sphere));
  std::mt19937 random(23);
  std::uniform_real_distribution<double> unit(-1, 1);
  for (int q = 0; q < 300; ++q) {
    Vec3 d(unit(random), unit(random), unit(random));
    if (d.norm() < 1e-3) continue;
    d.normalize();
    const double r =
        0.05 * (q % 2 == 0 ? 0.97 * std::abs(unit(random)) : 1.03 + std::abs(unit(random)));
    const Vec3 p = Vec3(0.1, -0.2, 0.3) + r * d;
    const bool inside = r < 0.05 * 0.97;
    EXPECT_EQ(outward.contains(p), inside) << r;
    EXPECT_EQ(inward.contains(p), inside) << r;
    EXPECT_NEAR(outward.windingNumber(p), inside ? 1 : 0, 1e-9);
    EXPECT_NEAR(inward.windingNumber(p), inside ? -1 : 0, 1e-9);
  }
  // A torus: the hole is outside; points on the mesh's symmetry planes (rays there graze edges
  // and vertices more often) too.
  const SurfaceIndex ring(torus(0.1, 0.03, 48, 24));
  EXPECT_FALSE(ring.contains(Vec3::Zero()));
  EXPECT_FALSE(ring.contains(Vec3(0.05, 0, 0)));
  EXPECT_TRUE(ring.contains(Vec3(0.1, 0, 0)));
  EXPECT_TRUE(ring.contains(Vec3(0, 0.1, 0.02)));
  EXPECT_TRUE(ring.contains(Vec3(-0.08, 0, 0)));
  EXPECT_FALSE(ring.contains(Vec3(0.1, 0, 0.04)));
  EXPECT_FALSE(ring.contains(Vec3(0.2, 0.2, 0)));
  for (int q = 0; q < 300; ++q) {
    const Vec3 p(0.15 * unit(random), 0.15 * unit(random), 0.05 * unit(random));
    const double rho = std::hypot(p.x(), p.y());
    const double tube = std::hypot(rho - 0.1, p.z());
    if (std::abs(tube - 0.03) < 0.002) continue;  // the facets lie up to 1 mm inside the torus
    EXPECT_EQ(ring.contains(p), tube < 0.03) << p.transpose();
  }
}

TEST(PlanningSurfaceIndex, ThousandsOfQueriesASecondOnLargeMeshes) {
  // 81,920 triangles.
  const TriangleSurface sphere =
      ellipsoid(Vec3::Zero(), Mat3::Identity(), Vec3(0.1, 0.07, 0.05), 6, "large");
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  const SurfaceIndex index(sphere);
  const auto t1 = std::chrono::steady_clock::now();
  const std::clock_t c1 = std::clock();
  std::mt19937 random(29);
  const int n = 2000;
  double sum = 0;
  for (int q = 0; q < n; ++q) {
    const Vec3 a = randomPoint(random, -0.15, 0.15);
    const Vec3 b = a + randomPoint(random, -0.05, 0.05);
    sum += index.segmentDistance(a, b).distance;
    sum += index.closestPoint(a).distance;
    sum += index.contains(a) ? 1 : 0;
    sum += index.segmentMeets(a, b, 0.001) ? 1 : 0;
  }
  const auto t2 = std::chrono::steady_clock::now();
  const std::clock_t c2 = std::clock();
  const double build = std::chrono::duration<double>(t1 - t0).count();
  const double queries = std::chrono::duration<double>(t2 - t1).count();
  std::cout << "SurfaceIndex on " << sphere.triangles.size() << " triangles: built in "
            << build * 1e3 << " ms; " << 4 * n / queries << " queries/s (segment distance, "
            << "closest point, inside, segment meets)\n";
  EXPECT_GT(sum, 0);
  // Brute force would take about 10^5 triangle tests a query, some 30 s for these 8,000
  // (processor time: the machine may be shared).
  EXPECT_LT(double(c2 - c1) / CLOCKS_PER_SEC, 2.0 * testing::kSlowdown);
  EXPECT_LT(double(c1 - c0) / CLOCKS_PER_SEC, 1.0 * testing::kSlowdown);
}

}  // namespace
}  // namespace haystack::planning
