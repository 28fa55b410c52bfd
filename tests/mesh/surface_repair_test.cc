#include "tools/mesh/surface_repair.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <regex>
#include <string>

#include "tests/mesh/surface_builders.h"

namespace haystack::testing {
namespace {

using tools::mesh::RepairedSurface;
using tools::mesh::RepairOptions;
using tools::mesh::repairSurface;
using tools::mesh::SurfaceDefect;
using tools::mesh::SurfaceKind;

/// The message of the SurfaceDefect that repairing `s` throws ("" when it does not throw).
std::string defectOf(const SurfaceMesh& s, SurfaceKind kind, const RepairOptions& options = {}) {
  try {
    repairSurface(s, kind, options);
  } catch (const SurfaceDefect& e) {
    return e.what();
  }
  return "";
}

/// The point "(x, y, z) m" after `after` in `message`.
Vec3 pointIn(const std::string& message, const std::string& after) {
  const std::regex pattern(after + R"( \(([-0-9.e+]+), ([-0-9.e+]+), ([-0-9.e+]+)\) m)");
  std::smatch m;
  if (!std::regex_search(message, m, pattern)) {
    ADD_FAILURE() << "no point after '" << after << "' in: " << message;
    return {};
  }
  return {std::stod(m[1]), std::stod(m[2]), std::stod(m[3])};
}

double distance(const Vec3& a, const Vec3& b) {
  return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

void expectClosedOutward(const RepairedSurface& r) {
  const EdgeCounts edges = edgeCounts(r.surface);
  EXPECT_EQ(edges.boundary, 0u);
  EXPECT_EQ(edges.other, 0u);
  EXPECT_GT(enclosedVolume(r.surface), 0);
  EXPECT_DOUBLE_EQ(r.enclosed_volume, enclosedVolume(r.surface));
}

TEST(SurfaceRepair, CleanSphereIsReturnedUnchanged) {
  const SurfaceMesh sphere = icosphere(3, 0.05);
  const RepairedSurface r = repairSurface(sphere, SurfaceKind::kClosed);
  EXPECT_TRUE(r.repairs.empty()) << r.repairs.front();
  EXPECT_EQ(r.surface.points, sphere.points);
  EXPECT_EQ(r.surface.triangles, sphere.triangles);
  EXPECT_EQ(r.boundary_loops, 0u);
  // The polyhedron is inside the sphere, close to it.
  const double ball = 4.0 / 3 * std::numbers::pi * std::pow(0.05, 3);
  EXPECT_LT(r.enclosed_volume, ball);
  EXPECT_GT(r.enclosed_volume, 0.97 * ball);
}

TEST(SurfaceRepair, CleanBoxIsReturnedUnchanged) {
  // Coplanar neighbours and exactly collinear points are not defects.
  const SurfaceMesh box = tessellatedBox(6, 0.03);
  const RepairedSurface r = repairSurface(box, SurfaceKind::kClosed);
  EXPECT_TRUE(r.repairs.empty());
  EXPECT_EQ(r.surface.triangles, box.triangles);
  EXPECT_NEAR(r.enclosed_volume, 2.7e-5, 1e-18);
}

TEST(SurfaceRepair, UnweldedTrianglesAreWeldedBack) {
  // As in an STL file: three points per triangle, moved by up to 0.3 µm (under the 1 µm weld
  // tolerance) as a single-precision round trip of millimetre coordinates would.
  const SurfaceMesh sphere = icosphere(3, 0.05);
  SurfaceMesh soup;
  for (const Tri& t : sphere.triangles) {
    Tri u;
    for (int k = 0; k < 3; ++k) {
      u[k] = soup.points.size();
      Vec3 p = sphere.points[t[k]];
      p[k] += 3e-7 * ((soup.points.size() % 3) - 1.0);
      soup.points.push_back(p);
    }
    soup.triangles.push_back(u);
  }
  const RepairedSurface r = repairSurface(soup, SurfaceKind::kClosed);
  EXPECT_EQ(r.surface.points.size(), sphere.points.size());
  EXPECT_EQ(r.surface.triangles.size(), sphere.triangles.size());
  ASSERT_EQ(r.repairs.size(), 1u);
  const std::size_t welded = 3 * sphere.triangles.size() - sphere.points.size();
  EXPECT_EQ(r.repairs[0], "welded " + std::to_string(welded / 1000) + "," +
                              std::to_string(welded % 1000) + " duplicate vertices");
  expectClosedOutward(r);
  EXPECT_NEAR(r.enclosed_volume, enclosedVolume(sphere), 1e-5 * enclosedVolume(sphere));
}

TEST(SurfaceRepair, RemovedTriangleIsFilled) {
  SurfaceMesh sphere = icosphere(5, 0.05);  // 5 mm triangles: under 5% of the 17 cm diagonal
  const double volume = enclosedVolume(sphere);
  sphere.triangles.erase(sphere.triangles.begin() + 100);
  const RepairedSurface r = repairSurface(sphere, SurfaceKind::kClosed);
  EXPECT_EQ(r.repairs, std::vector<std::string>{"filled 1 hole of 3 edges"});
  EXPECT_EQ(r.surface.triangles.size(), sphere.triangles.size() + 1);
  expectClosedOutward(r);
  EXPECT_NEAR(r.enclosed_volume, volume, 0.01 * volume);
}

TEST(SurfaceRepair, RemovedPatchIsFilled) {
  // The triangles within 6 mm of a vertex: a hole of 12 edges.
  SurfaceMesh sphere = icosphere(4, 0.05);
  const double volume = enclosedVolume(sphere);
  const Vec3 centre = sphere.points[40];
  std::erase_if(sphere.triangles, [&](const Tri& t) {
    for (std::size_t v : t)
      if (distance(sphere.points[v], centre) < 0.006) return true;
    return false;
  });
  RepairOptions options;
  options.max_hole_fraction = 0.3;  // the hole is ~3 cm around on a 17 cm diagonal
  const RepairedSurface r = repairSurface(sphere, SurfaceKind::kClosed, options);
  std::vector<bool> used(sphere.points.size(), false);
  for (const Tri& t : sphere.triangles)
    for (std::size_t v : t) used[v] = true;
  const auto unused = static_cast<std::size_t>(std::count(used.begin(), used.end(), false));
  ASSERT_EQ(r.repairs.size(), 2u);
  EXPECT_EQ(r.repairs[0], "dropped " + std::to_string(unused) + " unused vertices");
  EXPECT_EQ(r.repairs[1].rfind("filled 1 hole of ", 0), 0u) << r.repairs[1];
  EXPECT_EQ(r.surface.points.size(), sphere.points.size() - unused + 1);  // + the fan's centre
  expectClosedOutward(r);
  EXPECT_NEAR(r.enclosed_volume, volume, 0.01 * volume);
  // With the default fraction (5%, 8.7 mm) it is too large.
  EXPECT_NE(defectOf(sphere, SurfaceKind::kClosed).find("is too large to fill"), std::string::npos);
}

TEST(SurfaceRepair, FlippedTrianglesAreReoriented) {
  SurfaceMesh sphere = icosphere(3, 0.05);
  const double volume = enclosedVolume(sphere);
  std::size_t flipped = 0;
  for (std::size_t t = 0; t < sphere.triangles.size(); t += 7, ++flipped)
    std::swap(sphere.triangles[t][0], sphere.triangles[t][1]);
  const RepairedSurface r = repairSurface(sphere, SurfaceKind::kClosed);
  EXPECT_EQ(r.repairs, std::vector<std::string>{"flipped " + std::to_string(flipped) +
                                                " triangles to make the orientation consistent"});
  expectClosedOutward(r);
  EXPECT_NEAR(r.enclosed_volume, volume, 1e-12 * volume);
}

TEST(SurfaceRepair, InsideOutSphereIsTurnedOutward) {
  SurfaceMesh sphere = icosphere(3, 0.05);
  const double volume = enclosedVolume(sphere);
  for (Tri& t : sphere.triangles) std::swap(t[1], t[2]);
  const RepairedSurface r = repairSurface(sphere, SurfaceKind::kClosed);
  EXPECT_EQ(r.repairs,
            std::vector<std::string>{"turned 1 inside-out piece (1,280 triangles) outward"});
  expectClosedOutward(r);
  EXPECT_NEAR(r.enclosed_volume, volume, 1e-12 * volume);
}

TEST(SurfaceRepair, SpeckIsDroppedAndLargePiecesKept) {
  const SurfaceMesh sphere = icosphere(4, 0.05);
  const SurfaceMesh speck = icosphere(0, 0.001, {0.2, 0, 0});
  const RepairedSurface r = repairSurface(merged(sphere, speck), SurfaceKind::kClosed);
  EXPECT_EQ(r.repairs,
            (std::vector<std::string>{"dropped 1 disconnected fragment of 20 triangles"}));
  EXPECT_EQ(r.surface.points, sphere.points);
  EXPECT_EQ(r.surface.triangles, sphere.triangles);
  // Two vessels of similar size are both kept.
  const SurfaceMesh two = merged(sphere, icosphere(3, 0.02, {0.2, 0, 0}));
  const RepairedSurface both = repairSurface(two, SurfaceKind::kClosed);
  EXPECT_TRUE(both.repairs.empty());
  EXPECT_DOUBLE_EQ(both.enclosed_volume, enclosedVolume(two));
}

TEST(SurfaceRepair, AFinIsDropped) {
  const SurfaceMesh sphere = icosphere(3, 0.05);
  SurfaceMesh finned = sphere;
  const Tri t = sphere.triangles[10];
  finned.points.push_back({0.2, 0.2, 0.2});
  finned.triangles.push_back({t[0], t[1], finned.points.size() - 1});
  const RepairedSurface r = repairSurface(finned, SurfaceKind::kClosed);
  EXPECT_EQ(r.repairs, (std::vector<std::string>{"dropped 1 fin triangle (on an edge of more than "
                                                 "two triangles, free on their other edges)"}));
  EXPECT_EQ(r.surface.points, sphere.points);
  EXPECT_EQ(r.surface.triangles, sphere.triangles);
}

// Two voxel blocks of a segmentation touching along an edge: each edge of the contact has four
// triangles. They come apart into two closed blocks, each with its own copy of the contact.
TEST(SurfaceRepair, BlocksTouchingAlongAnEdgeAreSplitApart) {
  const double side = 0.02;
  const SurfaceMesh a = tessellatedBox(4, side);
  SurfaceMesh b = a;
  for (Vec3& p : b.points) {
    p[0] += side;
    p[1] += side;
  }
  const SurfaceMesh touching = merged(a, b);
  for (SurfaceKind kind : {SurfaceKind::kClosed, SurfaceKind::kOpenSkin}) {
    const RepairedSurface r = repairSurface(touching, kind);
    ASSERT_EQ(r.repairs.size(), 2u);
    EXPECT_EQ(r.repairs[0], "welded 5 duplicate vertices");
    EXPECT_EQ(r.repairs[1],
              "split 4 non-manifold edges (16 triangles on them) into sheets, and 5 vertices "
              "where separate fans met into 10 (each moved a tenth of an edge into its fan)");
    const EdgeCounts edges = edgeCounts(r.surface);
    EXPECT_EQ(edges.boundary, 0u);
    EXPECT_EQ(edges.other, 0u);
    EXPECT_EQ(r.surface.points.size(), a.points.size() + b.points.size());
    // The blocks less the slivers the moved contact vertices cut off: within 1 %.
    const double volume = enclosedVolume(r.surface);
    EXPECT_NEAR(volume, 2 * side * side * side, 0.01 * 2 * side * side * side);
    EXPECT_LT(volume, 2 * side * side * side);
    // The sheets no longer touch: every vertex of the contact line moved off it, into its block.
    for (const Vec3& p : r.surface.points)
      EXPECT_GT(std::hypot(p[0] - side, p[1] - side), 1e-4) << p[0] << " " << p[1] << " " << p[2];
  }
}

// Two spheres touching at one vertex, welded into one: the vertex joins two closed fans (a
// bow-tie); each sphere gets its own copy of it.
TEST(SurfaceRepair, ABowTieVertexIsSplit) {
  const SurfaceMesh a = icosphere(2, 0.05);
  const Vec3 tip = a.points[0];
  SurfaceMesh b = a;
  for (Vec3& p : b.points)
    for (int k = 0; k < 3; ++k) p[k] = 2 * tip[k] - p[k];  // point reflection through the tip
  for (Tri& t : b.triangles) std::swap(t[1], t[2]);
  const RepairedSurface r = repairSurface(merged(a, b), SurfaceKind::kClosed);
  EXPECT_EQ(r.repairs,
            (std::vector<std::string>{"welded 1 duplicate vertex",
                                      "split 1 vertex where separate fans met into 2 (each moved "
                                      "a tenth of an edge into its fan)"}));
  expectClosedOutward(r);
  EXPECT_NEAR(r.enclosed_volume, 2 * enclosedVolume(a), 0.01 * enclosedVolume(a));
  // The two copies: a tenth of an edge (1.5 mm) from the tip, on either side of it.
  std::size_t near_tip = 0;
  for (const Vec3& p : r.surface.points) {
    const double d = distance(p, tip);
    if (d < 0.01) {
      ++near_tip;
      EXPECT_GT(d, 1e-4);
    }
  }
  EXPECT_EQ(near_tip, 2u);
}

TEST(SurfaceRepair, OverlappingSpheresAreRejectedAsSelfIntersecting) {
  const SurfaceMesh s = merged(icosphere(3, 0.05), icosphere(3, 0.05, {0.05, 0.01, 0}));
  const std::string message = defectOf(s, SurfaceKind::kClosed);
  EXPECT_EQ(message.rfind("it intersects itself: ", 0), 0u) << message;
  // The crossing is on both spheres (within the polyhedra's sag, 0.3 mm).
  const Vec3 p = pointIn(message, "cross at");
  EXPECT_NEAR(distance(p, {0, 0, 0}), 0.05, 5e-4);
  EXPECT_NEAR(distance(p, {0.05, 0.01, 0}), 0.05, 5e-4);
}

TEST(SurfaceRepair, LargeTrianglesCuttingThroughAreFound) {
  // A tetrahedron whose faces are ten times the sphere's size, one face through the sphere's
  // centre: its triangles are tested against all the others, not through the grid.
  SurfaceMesh tet{{{-0.3, -0.3, 0}, {0.3, -0.3, 0}, {0, 0.3, 0}, {0, 0, -0.4}},
                  {{0, 1, 2}, {0, 3, 1}, {1, 3, 2}, {2, 3, 0}}};
  RepairOptions options;
  options.max_fragment_fraction = 0;  // keep the 4 triangles
  const std::string message =
      defectOf(merged(icosphere(3, 0.05), tet), SurfaceKind::kClosed, options);
  EXPECT_EQ(message.rfind("it intersects itself: ", 0), 0u) << message;
  EXPECT_NE(message.find(" and triangle 1,28"), std::string::npos) << message;  // the tet's
  const Vec3 p = pointIn(message, "cross at");
  EXPECT_NEAR(p[2], 0, 1e-12);
  EXPECT_NEAR(std::hypot(p[0], p[1]), 0.05, 5e-4);
}

TEST(SurfaceRepair, BigHoleInAClosedSurfaceIsRejected) {
  SurfaceMesh sphere = icosphere(3, 0.05);
  std::erase_if(sphere.triangles, [&](const Tri& t) { return sphere.points[t[0]][2] > 0.04; });
  const std::string message = defectOf(sphere, SurfaceKind::kClosed);
  EXPECT_EQ(message.rfind("a hole of ", 0), 0u) << message;
  EXPECT_NE(message.find("is too large to fill, at ("), std::string::npos) << message;
  EXPECT_NEAR(pointIn(message, "fill, at")[2], 0.04, 0.01);
}

TEST(SurfaceRepair, OpenBandIsAcceptedAsSkinWithTwoLoops) {
  const SurfaceMesh band = openBand(64, 20, 0.1, 0.2);
  const RepairedSurface r = repairSurface(band, SurfaceKind::kOpenSkin);
  EXPECT_TRUE(r.repairs.empty());
  EXPECT_EQ(r.boundary_loops, 2u);
  EXPECT_EQ(r.surface.triangles, band.triangles);
  EXPECT_EQ(r.enclosed_volume, 0);
  EXPECT_EQ(defectOf(band, SurfaceKind::kClosed).rfind("2 holes are too large to fill", 0), 0u);
}

TEST(SurfaceRepair, SmallHoleInTheSkinIsFilledAndInwardSkinTurned) {
  SurfaceMesh band = openBand(64, 20, 0.1, 0.2);
  band.triangles.erase(band.triangles.begin() + 64 * 20);  // mid-height
  RepairOptions options;
  options.max_hole_fraction = 0.2;  // 7 cm: the 3 cm hole, not the 63 cm cut loops
  const RepairedSurface r = repairSurface(band, SurfaceKind::kOpenSkin, options);
  EXPECT_EQ(r.repairs, std::vector<std::string>{"filled 1 hole of 3 edges"});
  EXPECT_EQ(r.boundary_loops, 2u);
  EXPECT_EQ(edgeCounts(r.surface).boundary, 2u * 64);
  EXPECT_EQ(edgeCounts(r.surface).other, 0u);

  for (Tri& t : band.triangles) std::swap(t[0], t[2]);
  const RepairedSurface turned = repairSurface(band, SurfaceKind::kOpenSkin, options);
  EXPECT_EQ(turned.repairs.back(), "turned 1 inside-out piece (2,560 triangles) outward");
  // Outward: the first triangle's normal points away from the axis.
  const Tri& t = turned.surface.triangles[0];
  const Vec3 &a = turned.surface.points[t[0]], &b = turned.surface.points[t[1]],
             &c = turned.surface.points[t[2]];
  const double nx = (b[1] - a[1]) * (c[2] - a[2]) - (b[2] - a[2]) * (c[1] - a[1]);
  const double ny = (b[2] - a[2]) * (c[0] - a[0]) - (b[0] - a[0]) * (c[2] - a[2]);
  EXPECT_GT(nx * a[0] + ny * a[1], 0);
}

TEST(SurfaceRepair, MoebiusStripIsRejected) {
  SurfaceMesh strip;
  const int n = 40;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * i / n;
    for (double s : {-0.01, 0.01}) {
      const double r = 0.05 + s * std::cos(a / 2);
      strip.points.push_back({r * std::cos(a), r * std::sin(a), s * std::sin(a / 2)});
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    // After one turn the two edges of the strip swap.
    const std::size_t j0 = j == 0 ? 1 : 2 * j, j1 = j == 0 ? 0 : 2 * j + 1;
    strip.triangles.push_back({2 * i, j0, j1});
    strip.triangles.push_back({2 * i, j1, 2 * i + 1});
  }
  const std::string message = defectOf(strip, SurfaceKind::kOpenSkin);
  EXPECT_EQ(message.rfind("it cannot be oriented consistently (Möbius-like)", 0), 0u) << message;
}

TEST(SurfaceRepair, DegenerateAndDuplicateTrianglesAreRemoved) {
  // Split the edge a-b of one triangle at its midpoint m, and close the T-junction with a
  // zero-area triangle (a, b, m), as marching-cubes output can have.
  SurfaceMesh sphere = icosphere(3, 0.05);
  const double volume = enclosedVolume(sphere);
  const Tri t = sphere.triangles[5];
  const std::size_t a = t[0], b = t[1], c = t[2], m = sphere.points.size();
  Vec3 mid;
  for (int k = 0; k < 3; ++k) mid[k] = (sphere.points[a][k] + sphere.points[b][k]) / 2;
  sphere.points.push_back(mid);
  sphere.triangles[5] = {a, m, c};
  sphere.triangles.push_back({m, b, c});
  sphere.triangles.push_back({a, b, m});
  sphere.triangles.push_back({a, a, b});            // a repeated vertex
  sphere.triangles.push_back(sphere.triangles[0]);  // a duplicate
  sphere.points.push_back({1, 1, 1});               // unused
  const RepairedSurface r = repairSurface(sphere, SurfaceKind::kClosed);
  EXPECT_EQ(r.repairs, (std::vector<std::string>{
                           "dropped 1 unused vertex", "dropped 1 triangle with a repeated vertex",
                           "removed 1 zero-area triangle (the neighbour across the long edge "
                           "split at the middle vertex)",
                           "dropped 1 duplicate triangle"}));
  EXPECT_EQ(r.surface.triangles.size(), 1280u + 2);
  expectClosedOutward(r);
  EXPECT_NEAR(r.enclosed_volume, volume, 1e-12 * volume);
}

TEST(SurfaceRepair, GeometryOnlySurfacesMayOverlapTouchAndBeOpen) {
  // A vessel tree of overlapping tubes, open: used as given, nothing to repair.
  const SurfaceMesh a = icosphere(2, 0.05);
  SurfaceMesh s = merged(a, icosphere(2, 0.05, {0.05, 0.01, 0}));
  s.triangles.pop_back();
  const RepairedSurface clean = repairSurface(s, SurfaceKind::kGeometryOnly);
  EXPECT_TRUE(clean.repairs.empty());
  EXPECT_EQ(clean.surface.points, s.points);
  EXPECT_EQ(clean.surface.triangles, s.triangles);
  // A bone touching the first at a vertex and a duplicate triangle: the clean-up still runs
  // (the shared vertex welded, the duplicate dropped), the bow-tie stays.
  SurfaceMesh touching = a;
  for (Vec3& p : touching.points)
    for (int k = 0; k < 3; ++k) p[k] = 2 * a.points[0][k] - p[k];
  for (Tri& t : touching.triangles) std::swap(t[1], t[2]);
  SurfaceMesh dirty = merged(s, touching);
  dirty.triangles.push_back(dirty.triangles[5]);
  const RepairedSurface r = repairSurface(dirty, SurfaceKind::kGeometryOnly);
  EXPECT_EQ(r.repairs, (std::vector<std::string>{"welded 1 duplicate vertex",
                                                 "dropped 1 duplicate triangle"}));
  EXPECT_EQ(r.surface.triangles.size(), dirty.triangles.size() - 1);
  EXPECT_EQ(r.surface.points.size(), dirty.points.size() - 1);
  EXPECT_EQ(r.enclosed_volume, 0);
}

TEST(SurfaceRepair, NothingLeftAndBadIndicesAreRejected) {
  SurfaceMesh flat{{{0, 0, 0}, {1, 0, 0}}, {{0, 0, 1}, {1, 1, 0}}};
  EXPECT_EQ(defectOf(flat, SurfaceKind::kClosed), "no triangle left");
  flat.triangles.push_back({0, 1, 2});
  EXPECT_EQ(defectOf(flat, SurfaceKind::kClosed),
            "triangle 2 refers to vertex 2, but there are 2 vertices");
}

}  // namespace
}  // namespace haystack::testing
