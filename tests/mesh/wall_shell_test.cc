// skinPatch and wallShell: the closed surface of a wall under an open skin (patient 1's skin
// against its shipped abdominal wall, an open tube against the annulus), its orientation, the
// offset that folds, and the patch kept around a point.

#include "tools/mesh/wall_shell.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <regex>
#include <set>
#include <string>

#include "tests/mesh/mesh_checks.h"
#include "tests/mesh/surface_fixtures.h"
#include "tests/test_support.h"
#include "tools/mesh/surface_volume_mesher.h"

namespace haystack {
namespace {

namespace mesh = tools::mesh;
using testing::closedAndConsistent;
using testing::tubeSurface;
const std::string kPatient1 = std::string(HAYSTACK_SCENES_DIR) + "/datasets/patient1/";

class WallShellTest : public testing::DiagnosticsTest {};

/// π (R² - r²) L, m³.
double annulus(double outer, double inner, double length) {
  return std::numbers::pi * (outer * outer - inner * inner) * length;
}

TEST_F(WallShellTest, Patient1SkinGivesTheShippedWallsVolume) {
  const auto patient = nlohmann::json::parse(testing::readFile(kPatient1 + "patient.json"));
  const double thickness = patient["wall"]["thickness"];
  const auto offset = patient["liver"]["offset"];  // the liver's centre, under the skin
  auto skin = load(testing::surfaceScene("skin.msh"), kPatient1 + "scene.scn");
  auto wall = load(testing::volumeScene("abdominal_wall.msh"), kPatient1 + "scene.scn");
  const auto& shipped = testing::topologyOf(*wall);
  const double volume = testing::tetQuality(shipped.positions(), shipped.tetrahedra()).volume;
  const mesh::SurfaceMesh input = testing::surfaceOf(testing::topologyOf(*skin));
  const mesh::SurfaceMesh shell =
      mesh::wallShell(input, thickness, Vec3(offset[0], offset[1], offset[2]));
  EXPECT_TRUE(closedAndConsistent(shell.triangles));
  EXPECT_NEAR(mesh::enclosedVolume(shell), volume, 0.02 * volume);  // positive: outward
  // The skin's triangles come first and face away from the body (the skin's own normals).
  for (std::size_t f = 0; f < input.triangles.size(); ++f)
    ASSERT_EQ(shell.triangles[2 * f], input.triangles[f]);
  // Meshed (smaller than the shipped 25,000 here: the point is the volume).
  const auto start = std::chrono::steady_clock::now();
  const mesh::GeneratedMesh m = mesh::meshEnclosedVolume(shell, 6000);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const mesh::MeshQuality q = mesh::computeQuality(m.mesh);
  std::printf(
      "patient 1 wall: shell %+.2f%%, %zu tetrahedra in %.2f s, radius ratio min %.3f mean %.3f, "
      "volume %+.2f%% of the shipped wall's\n",
      100 * (mesh::enclosedVolume(shell) / volume - 1), m.mesh.tets.size(), seconds,
      q.min_radius_ratio, q.mean_radius_ratio, 100 * (q.volume / volume - 1));
  EXPECT_NEAR(double(m.mesh.tets.size()), 6000, 0.03 * 6000);
  EXPECT_EQ(q.inverted, 0u);
  EXPECT_GE(q.min_radius_ratio, 0.15);
  EXPECT_NEAR(q.volume, volume, 0.02 * volume);
  // The outer surface keeps the skin's shape: the wall's bounding box is the shipped one's.
  const mesh::MeshQuality expected = [&] {
    mesh::TetMesh t;
    for (const Vec3& p : shipped.positions()) t.points.push_back({p.x(), p.y(), p.z()});
    return mesh::computeQuality(t);
  }();
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(q.min[k], expected.min[k], 1e-3) << "axis " << k;
    EXPECT_NEAR(q.max[k], expected.max[k], 1e-3) << "axis " << k;
  }
}

TEST_F(WallShellTest, OpenTubeGivesTheAnnulusOnEitherSideInEitherOrientation) {
  const double radius = 0.1, length = 0.2, thickness = 0.02;
  const mesh::SurfaceMesh tube = tubeSurface(radius, length, 96, 24);
  const double inwards = annulus(radius, radius - thickness, length);
  for (const bool flip : {false, true}) {
    SCOPED_TRACE(flip ? "normals towards the axis" : "normals away from the axis");
    const mesh::SurfaceMesh skin = flip ? testing::reversed(tube) : tube;
    const mesh::SurfaceMesh shell = mesh::wallShell(skin, thickness, {0.01, 0, 0});
    EXPECT_TRUE(closedAndConsistent(shell.triangles));
    EXPECT_NEAR(mesh::enclosedVolume(shell), inwards, 0.02 * inwards);
    // The copy lies on the inner cylinder.
    for (std::size_t i = tube.points.size(); i < 2 * tube.points.size(); ++i)
      ASSERT_NEAR(std::hypot(shell.points[i][1], shell.points[i][2]), radius - thickness, 1e-3);
  }
  // The body outside the tube: the wall grows outwards.
  const double outwards = annulus(radius + thickness, radius, length);
  const mesh::SurfaceMesh shell = mesh::wallShell(tube, thickness, {0, 0.5, 0});
  EXPECT_TRUE(closedAndConsistent(shell.triangles));
  EXPECT_NEAR(mesh::enclosedVolume(shell), outwards, 0.02 * outwards);
}

TEST_F(WallShellTest, OpenTubesWallMeshesToTheAnnulus) {
  const double radius = 0.1, length = 0.2, thickness = 0.02;
  const mesh::GeneratedMesh m = mesh::meshEnclosedVolume(
      mesh::wallShell(tubeSurface(radius, length, 96, 24), thickness, {0, 0, 0}), 4000);
  const mesh::MeshQuality q = mesh::computeQuality(m.mesh);
  EXPECT_NEAR(double(m.mesh.tets.size()), 4000, 0.03 * 4000);
  EXPECT_EQ(q.inverted, 0u);
  EXPECT_GE(q.min_radius_ratio, 0.15);
  const double expected = annulus(radius, radius - thickness, length);
  EXPECT_NEAR(q.volume, expected, 0.02 * expected);
}

double distance(const Vec3& a, const Vec3& b) {
  return std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

/// A skin-like sheet in z = 0 over [-L, L]² (m), n x n squares split in two, normals up (out of
/// the body below), with a bump of `height` and width `sigma` at the origin:
/// z = height exp(-(x² + y²) / sigma²), whose radius of curvature at the top is sigma² / (2
/// height).
mesh::SurfaceMesh bumpedSheet(double half, std::size_t n, double height, double sigma) {
  mesh::SurfaceMesh s;
  for (std::size_t j = 0; j <= n; ++j)
    for (std::size_t i = 0; i <= n; ++i) {
      const double x = -half + 2 * half * double(i) / double(n);
      const double y = -half + 2 * half * double(j) / double(n);
      s.points.push_back({x, y, height * std::exp(-(x * x + y * y) / (sigma * sigma))});
    }
  auto at = [&](std::size_t i, std::size_t j) { return j * (n + 1) + i; };
  for (std::size_t j = 0; j < n; ++j)
    for (std::size_t i = 0; i < n; ++i) {
      s.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      s.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return s;
}

TEST_F(WallShellTest, TheWallThinsWhereTheSkinCurvesMoreTightlyThanItsThickness) {
  // A bump 1 cm high, of radius 5 mm at its top, under a wall of 25 mm: a full-depth copy turns
  // over there (the normals are averaged over about the thickness, so less tight bumps pass).
  const double thickness = 0.025;
  const mesh::SurfaceMesh skin = bumpedSheet(0.1, 60, 0.01, 0.01);
  mesh::WallShellReport report;
  const mesh::SurfaceMesh shell = mesh::wallShell(skin, thickness, {0, 0, -0.1}, &report);
  EXPECT_TRUE(closedAndConsistent(shell.triangles));
  EXPECT_GT(mesh::enclosedVolume(shell), 0);
  // Thinned around the bump only, not below a fifth of the thickness.
  EXPECT_GT(report.thinned_vertices, 0u);
  EXPECT_LT(report.thinned_vertices, skin.points.size() / 2);
  EXPECT_LT(report.min_thickness, 0.7 * thickness + 1e-12);
  EXPECT_GE(report.min_thickness, 0.2 * thickness);
  EXPECT_LT(std::hypot(report.thinnest_at[0], report.thinnest_at[1]), 0.02);
  const std::size_t n = skin.points.size();
  double deepest = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double depth = distance(skin.points[i], shell.points[n + i]);
    deepest = std::max(deepest, depth);
    // Full depth away from the bump (the taper of 1 in 5 back to it within 7 cm).
    if (std::hypot(skin.points[i][0], skin.points[i][1]) > 0.1) {
      EXPECT_NEAR(depth, thickness, 1e-12) << i;
    }
    EXPECT_GE(depth, report.min_thickness - 1e-12) << i;
  }
  EXPECT_NEAR(deepest, thickness, 1e-12);
  // No copied triangle turned over: each keeps its original's orientation.
  for (std::size_t f = 0; f < skin.triangles.size(); ++f) {
    const mesh::Tri& t = skin.triangles[f];
    auto normal = [&](std::size_t offset) {
      const Eigen::Vector3d a(shell.points[t[0] + offset].data()),
          b(shell.points[t[1] + offset].data()), c(shell.points[t[2] + offset].data());
      return Eigen::Vector3d((b - a).cross(c - a));
    };
    ASSERT_GT(normal(0).dot(normal(n)), 0) << "triangle " << f;
  }
  // It meshes.
  const mesh::GeneratedMesh m = mesh::meshEnclosedVolume(shell, 3000);
  EXPECT_EQ(mesh::computeQuality(m.mesh).inverted, 0u);

  // The same skin without the bump: nothing to thin, the report says so.
  const mesh::SurfaceMesh flat =
      mesh::wallShell(bumpedSheet(0.1, 60, 0, 0.01), thickness, {0, 0, -0.1}, &report);
  EXPECT_EQ(report.thinned_vertices, 0u);
  EXPECT_EQ(report.min_thickness, thickness);
}

TEST_F(WallShellTest, ACurveTooTightForAFifthOfTheWallIsAnErrorSayingWhere) {
  // 2 cm of wall inside a tube of 3 mm radius: even 4 mm of wall passes through the axis.
  try {
    mesh::wallShell(tubeSurface(0.003, 0.1, 32, 10), 0.02, {0, 0, 0});
    FAIL() << "no error";
  } catch (const mesh::WallShellError& e) {
    EXPECT_TRUE(std::regex_search(
        e.what(),
        std::regex(
            "the wall's inner surface folds: moving the skin inwards turns "
            "[0-9]+ of its triangles by more than 60°, the worst at \\(.+\\) m, even with the "
            "wall thinned there to 0.004 m \\(a fifth of the thickness\\)")))
        << e.what();
  }
  // A tube of 15 mm under 20 mm of wall: thinned all round to 14 mm (0.7 of it), no error.
  mesh::WallShellReport report;
  const mesh::SurfaceMesh shell =
      mesh::wallShell(tubeSurface(0.015, 0.1, 32, 10), 0.02, {0, 0, 0}, &report);
  EXPECT_TRUE(closedAndConsistent(shell.triangles));
  EXPECT_NEAR(report.min_thickness, 0.014, 1e-12);
  EXPECT_EQ(report.thinned_vertices, tubeSurface(0.015, 0.1, 32, 10).points.size());
  EXPECT_THROW(mesh::wallShell(tubeSurface(0.1, 0.1, 32, 10), 0, {0, 0, 0}), mesh::WallShellError);
}

TEST_F(WallShellTest, InconsistentOrBrokenSkinIsAnError) {
  mesh::SurfaceMesh skin = tubeSurface(0.1, 0.1, 32, 10);
  std::swap(skin.triangles[40][1], skin.triangles[40][2]);
  try {
    mesh::wallShell(skin, 0.01, {0, 0, 0});
    FAIL() << "no error";
  } catch (const mesh::WallShellError& e) {
    EXPECT_TRUE(std::regex_search(e.what(), std::regex("the skin's edge at \\(.+\\) m has more "
                                                       "than two triangles, or two that are "
                                                       "oriented inconsistently")))
        << e.what();
  }
  skin = tubeSurface(0.1, 0.1, 32, 10);
  skin.triangles.back()[2] = skin.points.size();
  try {
    mesh::wallShell(skin, 0.01, {0, 0, 0});
    FAIL() << "no error";
  } catch (const mesh::WallShellError& e) {
    EXPECT_EQ(std::string(e.what()),
              "the skin: a triangle refers to vertex 352 of a surface of 352");
  }
  EXPECT_THROW(mesh::meshEnclosedVolume(skin, 100), mesh::MeshGenerationError);
}

TEST_F(WallShellTest, SkinPatchKeepsTheNearComponentCutSmoothlyByTheSphere) {
  // Two parallel tubes 25 cm apart; a sphere of 20 cm about a point just above the first one
  // reaches the second too, but only the first is kept, cut along the sphere.
  mesh::SurfaceMesh skin = tubeSurface(0.1, 0.4, 48, 20);
  const mesh::SurfaceMesh second = tubeSurface(0.1, 0.4, 48, 20, {0, 0.25, 0});
  const std::size_t first_points = skin.points.size();
  skin.points.insert(skin.points.end(), second.points.begin(), second.points.end());
  for (mesh::Tri t : second.triangles) {
    for (std::size_t& v : t) v += first_points;
    skin.triangles.push_back(t);
  }
  const Vec3 centre = {0.02, 0, 0.11};
  const double radius = 0.2;
  bool reaches_second = false;
  for (std::size_t v = first_points; v < skin.points.size(); ++v)
    reaches_second |= distance(skin.points[v], centre) < radius;
  ASSERT_TRUE(reaches_second) << "the test's sphere should reach the second tube";

  const mesh::SurfaceMesh patch = mesh::skinPatch(skin, centre, radius);
  auto normal = [](const mesh::SurfaceMesh& m, const mesh::Tri& t) {
    const Eigen::Vector3d a(m.points[t[0]].data()), b(m.points[t[1]].data()),
        c(m.points[t[2]].data());
    return Eigen::Vector3d((b - a).cross(c - a));
  };
  // The tube's orientation (which way its normals point, radially) is kept everywhere.
  const auto& p0 = skin.points[skin.triangles[0][0]];
  const double side = normal(skin, skin.triangles[0]).dot(Eigen::Vector3d(0, p0[1], p0[2]));
  const double edge = 0.4 / 20;  // the tube's longest edge, m
  double area = 0;
  for (const mesh::Tri& t : patch.triangles) {
    const Eigen::Vector3d n = normal(patch, t);
    area += n.norm() / 2;
    const auto& q = patch.points[t[0]];
    EXPECT_GT(n.dot(Eigen::Vector3d(0, q[1], q[2])) * side, 0);
  }
  for (const Vec3& q : patch.points) {
    EXPECT_NEAR(std::hypot(q[1], q[2]), 0.1, 1e-3);  // on the first tube (chords sag 0.2 mm)
    EXPECT_LE(distance(q, centre), radius + 0.2 * edge);
  }
  // The rim: on the sphere (within the snap of a fifth of an edge) or on the tube's own end.
  std::map<std::pair<std::size_t, std::size_t>, int> uses;
  for (const mesh::Tri& t : patch.triangles)
    for (int j = 0; j < 3; ++j) ++uses[std::minmax(t[j], t[(j + 1) % 3])];
  std::size_t rim = 0;
  for (const auto& [e, n] : uses) {
    if (n != 1) continue;
    for (std::size_t v : {e.first, e.second}) {
      const Vec3& q = patch.points[v];
      if (std::abs(std::abs(q[0]) - 0.2) < 1e-12) continue;
      EXPECT_NEAR(distance(q, centre), radius, 0.2 * edge);
      ++rim;
    }
  }
  EXPECT_GT(rim, 40u);
  // Its area: the tube's inside the ball, x from -0.18 to the end at 0.2; the strip of each
  // x is the arc where (y² + (z - 0.11)²) <= r² - (x - 0.02)², measured numerically.
  double exact = 0;
  const int nx = 2000, na = 2000;
  for (int i = 0; i < nx; ++i) {
    const double x = -0.2 + 0.4 * (i + 0.5) / nx;
    for (int k = 0; k < na; ++k) {
      const double angle = 2 * std::numbers::pi * (k + 0.5) / na;
      const Vec3 q = {x, 0.1 * std::cos(angle), 0.1 * std::sin(angle)};
      if (distance(q, centre) <= radius) exact += (0.4 / nx) * (2 * std::numbers::pi * 0.1 / na);
    }
  }
  EXPECT_NEAR(area, exact, 0.02 * exact);
  // Only used vertices.
  std::set<std::size_t> used;
  for (const mesh::Tri& t : patch.triangles) used.insert(t.begin(), t.end());
  EXPECT_EQ(used.size(), patch.points.size());
  // One boundary loop: the patch's wall is closed.
  EXPECT_TRUE(closedAndConsistent(mesh::wallShell(patch, 0.02, {0, 0, 0}).triangles));

  EXPECT_THROW(mesh::skinPatch(skin, centre, 1e-4), mesh::WallShellError);
  EXPECT_THROW(mesh::skinPatch(skin, centre, -1), mesh::WallShellError);
}

}  // namespace
}  // namespace haystack
