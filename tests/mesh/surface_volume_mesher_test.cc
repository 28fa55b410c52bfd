// meshEnclosedVolume: a closed surface's volume tetrahedralised by Gmsh at a target count (an
// ellipsoid, patient 1's liver surface against its shipped volume mesh), and the surfaces it
// refuses.

#include "tools/mesh/surface_volume_mesher.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <utility>

#include "tests/mesh/mesh_checks.h"
#include "tests/mesh/surface_fixtures.h"
#include "tests/test_support.h"
#include "tools/mesh/surface_repair.h"

namespace haystack {
namespace {

namespace mesh = tools::mesh;
using testing::ellipsoidSurface;
const std::string kPatient1 = std::string(HAYSTACK_SCENES_DIR) + "/datasets/patient1/";

class SurfaceVolumeMesherTest : public testing::DiagnosticsTest {};

void printQuality(const char* what, const mesh::GeneratedMesh& m, double seconds) {
  const mesh::MeshQuality q = mesh::computeQuality(m.mesh);
  std::printf(
      "%s: %zu tetrahedra, %zu nodes, %d passes, size %.4g m, %.2f s; radius ratio min %.3f mean "
      "%.3f, dihedral %.1f-%.1f deg, inverted %zu, volume %.6g m3\n",
      what, m.mesh.tets.size(), m.mesh.points.size(), m.passes, m.mesh_size, seconds,
      q.min_radius_ratio, q.mean_radius_ratio, q.min_dihedral_deg, q.max_dihedral_deg, q.inverted,
      q.volume);
}

/// Checks shared by every mesh: the count within 3%, none inverted or poor, a closed boundary,
/// the volume within `tolerance` (relative) of `volume`.
void expectGood(const mesh::GeneratedMesh& m, std::size_t target, double volume, double tolerance) {
  EXPECT_NEAR(double(m.mesh.tets.size()), double(target), 0.03 * target);
  EXPECT_LE(m.passes, 5);
  const mesh::MeshQuality q = mesh::computeQuality(m.mesh);
  EXPECT_EQ(q.inverted, 0u);
  EXPECT_GE(q.min_radius_ratio, 0.15);
  EXPECT_GT(q.mean_radius_ratio, 0.7);
  EXPECT_GT(q.min_dihedral_deg, 8.0);
  EXPECT_EQ(mesh::openEdgeCount(mesh::boundaryTriangles(m.mesh)), 0u);
  EXPECT_NEAR(q.volume, volume, tolerance * volume);
}

TEST_F(SurfaceVolumeMesherTest, EllipsoidHasTheTargetCountAndTheSurfacesVolume) {
  const mesh::SurfaceMesh surface =
      ellipsoidSurface(48, 96, {0.06, 0.05, 0.04}, {0.01, -0.02, 0.3});
  const double volume = mesh::enclosedVolume(surface);
  // The fine polyhedron's volume is close to the ellipsoid's: the test surface is what it says.
  ASSERT_NEAR(volume, 4.0 / 3 * std::numbers::pi * 0.06 * 0.05 * 0.04, 0.01 * volume);
  const auto start = std::chrono::steady_clock::now();
  const mesh::GeneratedMesh m = mesh::meshEnclosedVolume(surface, 6000);
  printQuality("ellipsoid", m,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  expectGood(m, 6000, volume, 0.01);
  // Remeshed, not the input's 9,024 triangles kept: about 1,500 at this size.
  EXPECT_LT(mesh::boundaryTriangles(m.mesh).size(), surface.triangles.size() / 2);
  // Its nodes stay on or inside the ellipsoid: (x/a)² + ... ≤ 1, within the chords' sag.
  for (const Vec3& p : m.mesh.points) {
    const double r2 = std::pow((p[0] - 0.01) / 0.06, 2) + std::pow((p[1] + 0.02) / 0.05, 2) +
                      std::pow((p[2] - 0.3) / 0.04, 2);
    ASSERT_LE(r2, 1 + 1e-6);
  }
}

TEST_F(SurfaceVolumeMesherTest, SameSurfaceGivesTheSameMesh) {
  const mesh::SurfaceMesh surface = ellipsoidSurface(16, 32, {0.05, 0.05, 0.05});
  const mesh::GeneratedMesh a = mesh::meshEnclosedVolume(surface, 800);
  const mesh::GeneratedMesh b = mesh::meshEnclosedVolume(surface, 800);
  EXPECT_EQ(a.mesh.points, b.mesh.points);
  EXPECT_EQ(a.mesh.tets, b.mesh.tets);
}

TEST_F(SurfaceVolumeMesherTest, Patient1LiverSurfaceGivesTheShippedLiversVolume) {
  auto surface = load(testing::surfaceScene("liver_surface.msh"), kPatient1 + "scene.scn");
  auto liver = load(testing::volumeScene("liver.msh"), kPatient1 + "scene.scn");
  const auto& shipped = testing::topologyOf(*liver);
  const double volume =
      testing::tetQuality(shipped.positions(), shipped.tetrahedra()).volume;  // m³
  const auto start = std::chrono::steady_clock::now();
  const mesh::GeneratedMesh m =
      mesh::meshEnclosedVolume(testing::surfaceOf(testing::topologyOf(*surface)), 15000);
  printQuality("patient 1 liver", m,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  std::printf("patient 1 liver: volume %+.2f%% of the shipped liver's\n",
              100 * (mesh::computeQuality(m.mesh).volume / volume - 1));
  expectGood(m, 15000, volume, 0.02);
}

TEST_F(SurfaceVolumeMesherTest, GmshsErrorIsTheMessage) {
  // Two spheres that cross each other: closed and outward, but Gmsh cannot fill them.
  mesh::SurfaceMesh surface = ellipsoidSurface(12, 24, {0.05, 0.05, 0.05});
  const mesh::SurfaceMesh other = ellipsoidSurface(12, 24, {0.05, 0.05, 0.05}, {0.04, 0, 0});
  const std::size_t offset = surface.points.size();
  surface.points.insert(surface.points.end(), other.points.begin(), other.points.end());
  for (mesh::Tri t : other.triangles) {
    for (std::size_t& v : t) v += offset;
    surface.triangles.push_back(t);
  }
  try {
    mesh::meshEnclosedVolume(surface, 1000);
    FAIL() << "no error";
  } catch (const mesh::MeshGenerationError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("Gmsh: Error: ", 0), 0u) << e.what();
  }
}

TEST_F(SurfaceVolumeMesherTest, RefusesOpenInwardAndEmptySurfaces) {
  mesh::SurfaceMesh open = ellipsoidSurface(4, 8, {1, 1, 1});
  open.triangles.pop_back();
  EXPECT_THROW(
      {
        try {
          mesh::meshEnclosedVolume(open, 100);
        } catch (const mesh::MeshGenerationError& e) {
          EXPECT_STREQ(e.what(),
                       "the surface is not closed: 3 edges are not shared by exactly two "
                       "triangles");
          throw;
        }
      },
      mesh::MeshGenerationError);
  EXPECT_THROW(
      {
        try {
          mesh::meshEnclosedVolume(testing::reversed(ellipsoidSurface(4, 8, {1, 1, 1})), 100);
        } catch (const mesh::MeshGenerationError& e) {
          EXPECT_NE(std::string(e.what()).find("encloses no volume"), std::string::npos)
              << e.what();
          EXPECT_NE(std::string(e.what()).find("normals inward"), std::string::npos) << e.what();
          throw;
        }
      },
      mesh::MeshGenerationError);
  EXPECT_THROW(mesh::meshEnclosedVolume({}, 100), mesh::MeshGenerationError);
  EXPECT_THROW(mesh::meshEnclosedVolume(ellipsoidSurface(4, 8, {1, 1, 1}), 0),
               mesh::MeshGenerationError);
}

/// A flat tetrahedron (a, b, c, d) lying on two tetrahedra by its faces at the diagonal b-d,
/// its faces at a-c on the boundary; c `lift` (m) above the plane of a, b, d.
mesh::TetMesh sliverOnTwoTetrahedra(double lift) {
  mesh::TetMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, lift}, {0, 1, 0}, {0.5, 0.5, -1}};
  for (mesh::Tet t : {mesh::Tet{0, 1, 2, 3}, mesh::Tet{0, 1, 3, 4}, mesh::Tet{1, 2, 3, 4}}) {
    if (mesh::signedVolume(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]) < 0)
      std::swap(t[0], t[1]);
    m.tets.push_back(t);
  }
  return m;
}

TEST(PeelBoundarySliversTest, RemovesAFlatTetrahedronOnTwoBoundaryFacesOnly) {
  mesh::TetMesh m = sliverOnTwoTetrahedra(0.02);
  const double sliver = mesh::signedVolume(m.points[0], m.points[1], m.points[2], m.points[3]);
  ASSERT_GT(std::abs(sliver), 0);
  const double before = mesh::computeQuality(m).volume;
  EXPECT_EQ(mesh::peelBoundarySlivers(m), 1u);
  ASSERT_EQ(m.tets.size(), 2u);
  EXPECT_EQ(mesh::computeQuality(m).inverted, 0u);
  EXPECT_EQ(mesh::openEdgeCount(mesh::boundaryTriangles(m)), 0u);
  EXPECT_NEAR(mesh::computeQuality(m).volume, before - std::abs(sliver), 1e-15);
  // Not flat (radius ratio over 0.15): kept.
  mesh::TetMesh tall = sliverOnTwoTetrahedra(0.6);
  ASSERT_GT(mesh::radiusRatio(tall.points[0], tall.points[1], tall.points[2], tall.points[3]),
            mesh::kSliverRadiusRatio);
  EXPECT_EQ(mesh::peelBoundarySlivers(tall), 0u);
  EXPECT_EQ(tall.tets.size(), 3u);
}

// What surface repair leaves as it is on purpose: slivers of non-zero area and handles (a
// small tunnel through the body). Both surfaces are remeshed by Gmsh, so neither reaches the
// tetrahedra.
TEST_F(SurfaceVolumeMesherTest, SliversAndAHandleAreRepairedAsTheyAreAndMesh) {
  // Slivers: on each of 20 edges of a sphere, a vertex 1 % of the way along, splitting the two
  // triangles beside it into two each (four triangles, two of them needles).
  mesh::SurfaceMesh sphere = mesh::icosphere(3);
  for (Vec3& p : sphere.points)
    for (double& c : p) c *= 0.05;
  for (std::size_t e = 0; e < 20; ++e) {
    const mesh::Tri t = sphere.triangles[7 * e];
    const std::size_t a = t[0], b = t[1], c = t[2];
    std::size_t u = 0;  // the triangle across a-b, its third vertex d
    while (!(std::count(sphere.triangles[u].begin(), sphere.triangles[u].end(), a) &&
             std::count(sphere.triangles[u].begin(), sphere.triangles[u].end(), b) && u != 7 * e))
      ++u;
    std::size_t d = 0;
    for (std::size_t v : sphere.triangles[u])
      if (v != a && v != b) d = v;
    Vec3 p;
    for (int k = 0; k < 3; ++k)
      p[k] = sphere.points[a][k] + 0.01 * (sphere.points[b][k] - sphere.points[a][k]);
    const std::size_t q = sphere.points.size();
    sphere.points.push_back(p);
    sphere.triangles[7 * e] = {a, q, c};
    sphere.triangles.push_back({q, b, c});
    sphere.triangles[u] = {b, q, d};
    sphere.triangles.push_back({q, a, d});
  }
  const mesh::RepairedSurface slivers = mesh::repairSurface(sphere, mesh::SurfaceKind::kClosed);
  EXPECT_TRUE(slivers.repairs.empty()) << slivers.repairs.front();
  const mesh::GeneratedMesh m = mesh::meshEnclosedVolume(slivers.surface, 2000);
  EXPECT_EQ(mesh::computeQuality(m.mesh).inverted, 0u);
  EXPECT_NEAR(mesh::computeQuality(m.mesh).volume, mesh::enclosedVolume(sphere),
              0.02 * mesh::enclosedVolume(sphere));

  // A handle: a torus (R = 4 cm, r = 1.5 cm) of 64 x 24 quads split in two, normals outward.
  mesh::SurfaceMesh torus;
  const int n = 64, m_around = 24;
  const double big = 0.04, small = 0.015;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m_around; ++j) {
      const double u = 2 * std::numbers::pi * i / n, v = 2 * std::numbers::pi * j / m_around;
      torus.points.push_back({(big + small * std::cos(v)) * std::cos(u),
                              (big + small * std::cos(v)) * std::sin(u), small * std::sin(v)});
    }
  auto at = [&](int i, int j) { return std::size_t((i % n) * m_around + j % m_around); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m_around; ++j) {
      torus.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      torus.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  const mesh::RepairedSurface handle = mesh::repairSurface(torus, mesh::SurfaceKind::kClosed);
  EXPECT_TRUE(handle.repairs.empty()) << handle.repairs.front();
  const double exact = 2 * std::numbers::pi * std::numbers::pi * big * small * small;
  EXPECT_NEAR(handle.enclosed_volume, exact, 0.02 * exact);
  const mesh::GeneratedMesh t = mesh::meshEnclosedVolume(handle.surface, 3000);
  EXPECT_EQ(mesh::computeQuality(t.mesh).inverted, 0u);
  // Gmsh's remeshed surface is coarser than the torus's polyhedron (its chords sag further).
  EXPECT_NEAR(mesh::computeQuality(t.mesh).volume, handle.enclosed_volume,
              0.03 * handle.enclosed_volume);
}

}  // namespace
}  // namespace haystack
