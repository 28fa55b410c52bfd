// The segment–triangle test behind the insertion controller's obstacles, on hand-made cases, and
// the triangle grid against a brute-force search.

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "components/controller/obstacle_geometry.h"

namespace haystack {
namespace {

using components::closestPointOnTriangle;
using components::closestSegmentTriangle;
using components::segmentMeetsTriangle;
using components::TriangleGrid;

// The triangle (0,0,0), (1,0,0), (0,1,0) in the plane z = 0.
const Vec3 kA(0, 0, 0), kB(1, 0, 0), kC(0, 1, 0);

TEST(SegmentTriangleTest, CrossingTheInteriorMeetsAtTheCrossingPoint) {
  const Vec3 p(0.2, 0.3, 1), q(0.2, 0.3, -2);
  const auto c = closestSegmentTriangle(p, q, kA, kB, kC);
  EXPECT_EQ(c.distance, 0.0);
  EXPECT_TRUE(c.on_segment.isApprox(Vec3(0.2, 0.3, 0)));
  EXPECT_TRUE(c.on_triangle.isApprox(c.on_segment));
  EXPECT_NEAR(c.segment_parameter, 1.0 / 3, 1e-15);
  EXPECT_TRUE(segmentMeetsTriangle(p, q, kA, kB, kC));
  EXPECT_TRUE(segmentMeetsTriangle(q, p, kC, kB, kA)) << "whatever the orientations";
  // Slanted through the interior.
  EXPECT_TRUE(segmentMeetsTriangle(Vec3(-1, 0.1, 1), Vec3(1, 0.1, -1), kA, kB, kC));
}

TEST(SegmentTriangleTest, TouchingAnEdgeOrAVertexMeets) {
  // Through the midpoint of the hypotenuse (x + y = 1), and through its far edge's vertices.
  EXPECT_TRUE(segmentMeetsTriangle(Vec3(0.5, 0.5, 1), Vec3(0.5, 0.5, -1), kA, kB, kC));
  EXPECT_TRUE(segmentMeetsTriangle(Vec3(0.3, 0, 1), Vec3(0.3, 0, -1), kA, kB, kC));
  EXPECT_TRUE(segmentMeetsTriangle(Vec3(1, 0, 1), Vec3(1, 0, -1), kA, kB, kC));
  EXPECT_TRUE(segmentMeetsTriangle(Vec3(0, 0, 1), Vec3(0, 0, -1), kA, kB, kC));
  // Just beside the hypotenuse (1 µm out): misses, at that distance.
  const Vec3 out = Vec3(0.5, 0.5, 0) + 1e-6 * Vec3(1, 1, 0).normalized();
  const auto c = closestSegmentTriangle(out + Vec3::UnitZ(), out - Vec3::UnitZ(), kA, kB, kC);
  EXPECT_NEAR(c.distance, 1e-6, 1e-15);
  EXPECT_FALSE(segmentMeetsTriangle(out + Vec3::UnitZ(), out - Vec3::UnitZ(), kA, kB, kC));
  EXPECT_TRUE(segmentMeetsTriangle(out + Vec3::UnitZ(), out - Vec3::UnitZ(), kA, kB, kC, 2e-6))
      << "within a margin";
  // A segment lying across an edge, in the plane (coplanar crossing).
  EXPECT_TRUE(segmentMeetsTriangle(Vec3(0.2, -1, 0), Vec3(0.2, 1, 0), kA, kB, kC));
}

TEST(SegmentTriangleTest, ParallelSegmentsMeetOnlyInThePlane) {
  // Parallel to the plane, 1 mm above the interior: misses, 1 mm away.
  const auto above = closestSegmentTriangle(Vec3(-1, 0.2, 1e-3), Vec3(2, 0.2, 1e-3), kA, kB, kC);
  EXPECT_NEAR(above.distance, 1e-3, 1e-15);
  EXPECT_NEAR(above.on_triangle.z(), 0.0, 1e-15);
  EXPECT_FALSE(segmentMeetsTriangle(Vec3(-1, 0.2, 1e-3), Vec3(2, 0.2, 1e-3), kA, kB, kC));
  // In the plane, inside the triangle, or outside it.
  EXPECT_TRUE(segmentMeetsTriangle(Vec3(0.1, 0.1, 0), Vec3(0.2, 0.2, 0), kA, kB, kC));
  EXPECT_FALSE(segmentMeetsTriangle(Vec3(2, 2, 0), Vec3(3, 2, 0), kA, kB, kC));
  // Parallel to an edge, beside it.
  const auto beside = closestSegmentTriangle(Vec3(0, -0.5, 0), Vec3(1, -0.5, 0), kA, kB, kC);
  EXPECT_NEAR(beside.distance, 0.5, 1e-15);
}

TEST(SegmentTriangleTest, EndingJustBeforeOrOnTheTriangle) {
  // A tip stopping 1 µm above the triangle misses; on it, it touches.
  EXPECT_FALSE(segmentMeetsTriangle(Vec3(0.2, 0.2, 1), Vec3(0.2, 0.2, 1e-6), kA, kB, kC));
  const auto c = closestSegmentTriangle(Vec3(0.2, 0.2, 1), Vec3(0.2, 0.2, 1e-6), kA, kB, kC);
  EXPECT_NEAR(c.distance, 1e-6, 1e-15);
  EXPECT_EQ(c.segment_parameter, 1.0) << "its end is the nearest point";
  EXPECT_TRUE(segmentMeetsTriangle(Vec3(0.2, 0.2, 1), Vec3(0.2, 0.2, 0), kA, kB, kC));
  EXPECT_TRUE(segmentMeetsTriangle(Vec3(0.2, 0.2, 1), Vec3(0.2, 0.2, 1e-6), kA, kB, kC, 1e-6));
  // Ending before the plane beside the triangle: nearest to an edge.
  const auto side = closestSegmentTriangle(Vec3(2, 2, 1), Vec3(2, 2, 0), kA, kB, kC);
  EXPECT_NEAR(side.distance, std::sqrt(2 * 1.5 * 1.5), 1e-12);
  EXPECT_TRUE(side.on_triangle.isApprox(Vec3(0.5, 0.5, 0)));
}

TEST(SegmentTriangleTest, DegenerateTrianglesAndSegments) {
  // A triangle flattened to a line (its edges): crossed, or passed 1 mm away.
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(2, 0, 0);
  EXPECT_TRUE(segmentMeetsTriangle(Vec3(1.5, -1, 0), Vec3(1.5, 1, 0), a, b, c));
  EXPECT_NEAR(closestSegmentTriangle(Vec3(1.5, -1, 1e-3), Vec3(1.5, 1, 1e-3), a, b, c).distance,
              1e-3, 1e-15);
  // A segment of zero length: a point.
  EXPECT_TRUE(segmentMeetsTriangle(Vec3(0.2, 0.2, 0), Vec3(0.2, 0.2, 0), kA, kB, kC));
  EXPECT_NEAR(closestSegmentTriangle(Vec3(0.2, 0.2, 2), Vec3(0.2, 0.2, 2), kA, kB, kC).distance,
              2.0, 1e-15);
}

TEST(SegmentTriangleTest, ClosestPointOnTriangleInEveryRegion) {
  EXPECT_TRUE(closestPointOnTriangle(Vec3(-1, -1, 3), kA, kB, kC).isApprox(kA));
  EXPECT_TRUE(closestPointOnTriangle(Vec3(2, -1, 3), kA, kB, kC).isApprox(kB));
  EXPECT_TRUE(closestPointOnTriangle(Vec3(-1, 2, 3), kA, kB, kC).isApprox(kC));
  EXPECT_TRUE(closestPointOnTriangle(Vec3(0.5, -1, 3), kA, kB, kC).isApprox(Vec3(0.5, 0, 0)));
  EXPECT_TRUE(closestPointOnTriangle(Vec3(-1, 0.5, 3), kA, kB, kC).isApprox(Vec3(0, 0.5, 0)));
  EXPECT_TRUE(closestPointOnTriangle(Vec3(1, 1, 3), kA, kB, kC).isApprox(Vec3(0.5, 0.5, 0)));
  EXPECT_TRUE(closestPointOnTriangle(Vec3(0.2, 0.3, 3), kA, kB, kC).isApprox(Vec3(0.2, 0.3, 0)));
}

TEST(TriangleGridTest, FindsWhatABruteForceSearchFinds) {
  // 2,000 small triangles scattered in a 10 x 5 x 1 box (fixed seed), 200 query boxes.
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<Vec3> points;
  std::vector<Triangle> triangles;
  for (Index t = 0; t < 2000; ++t) {
    const Vec3 centre(10 * unit(random), 5 * unit(random), unit(random));
    for (int k = 0; k < 3; ++k)
      points.push_back(centre + 0.2 * Vec3(unit(random), unit(random), unit(random)));
    triangles.push_back({3 * t, 3 * t + 1, 3 * t + 2});
  }
  TriangleGrid grid;
  grid.build(points, triangles);
  std::vector<Index> found;
  std::size_t total = 0;
  for (int q = 0; q < 200; ++q) {
    const Vec3 lo(11 * unit(random) - 0.5, 6 * unit(random) - 0.5, 2 * unit(random) - 0.5);
    const Vec3 hi = lo + Vec3(unit(random), unit(random), unit(random));
    grid.candidates(lo, hi, found);
    std::vector<Index> expected;
    const Eigen::AlignedBox3d query(lo, hi);
    for (Index t = 0; t < triangles.size(); ++t) {
      Eigen::AlignedBox3d box(points[triangles[t][0]]);
      box.extend(points[triangles[t][1]]).extend(points[triangles[t][2]]);
      if (box.intersects(query)) expected.push_back(t);
    }
    EXPECT_EQ(found, expected) << "query " << q;
    total += found.size();
  }
  EXPECT_GT(total, 200u) << "the queries found something";
  // Far from everything: nothing.
  grid.candidates(Vec3(20, 20, 20), Vec3(21, 21, 21), found);
  EXPECT_TRUE(found.empty());
  // Rebuilt at moved points, it follows them.
  for (Vec3& p : points) p.x() += 100;
  grid.build(points, triangles);
  grid.candidates(Vec3(-1, -1, -1), Vec3(11, 6, 2), found);
  EXPECT_TRUE(found.empty());
  grid.candidates(Vec3(99, -1, -1), Vec3(111, 6, 2), found);
  EXPECT_EQ(found.size(), triangles.size());
}

TEST(TriangleGridTest, FlatAndEmptySets) {
  TriangleGrid grid;
  std::vector<Index> found;
  grid.build({}, {});
  EXPECT_TRUE(grid.empty());
  grid.candidates(Vec3(-1, -1, -1), Vec3(1, 1, 1), found);
  EXPECT_TRUE(found.empty());
  // One triangle in the plane z = 0 (a flat bounding box).
  grid.build({kA, kB, kC}, {{0, 1, 2}});
  grid.candidates(Vec3(0.1, 0.1, -1), Vec3(0.2, 0.2, 1), found);
  EXPECT_EQ(found, std::vector<Index>{0});
  grid.candidates(Vec3(0.1, 0.1, 0.5), Vec3(0.2, 0.2, 1), found);
  EXPECT_TRUE(found.empty());
}

}  // namespace
}  // namespace haystack
