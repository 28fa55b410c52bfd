#pragma once

// Test geometry for the planner's tests: skins, targets and obstacles with known answers.
// Lengths in m.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "components/loader/mesh_gmsh_loader.h"
#include "plugins/planning/planning_types.h"
#include "tools/mesh/surface_mesh.h"

namespace haystack::planning::testing {

/// How much slower than the release build this one runs, for the tests' timing bounds: the
/// sanitizers (about 5x) and unoptimised builds (Eigen at -O0, about 20x).
#if defined(__SANITIZE_ADDRESS__)
inline constexpr double kSlowdown = 10;
#elif !defined(__OPTIMIZE__)
inline constexpr double kSlowdown = 30;
#else
inline constexpr double kSlowdown = 1;
#endif

/// A flat square grid skin in the plane z = height over [-half, half]², `cells` squares a side,
/// each split in two; normals +z (`up`) or -z.
inline TriangleSurface gridSkin(double half, int cells, double height = 0, bool up = true) {
  TriangleSurface s;
  s.name = "/Skin/surface";
  const int n = cells + 1;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      s.points.push_back(Vec3(-half + 2 * half * i / cells, -half + 2 * half * j / cells, height));
  auto at = [&](int i, int j) { return Index(j * n + i); };
  for (int j = 0; j < cells; ++j)
    for (int i = 0; i < cells; ++i) {
      const Index a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
      if (up) {
        s.triangles.push_back({a, b, c});
        s.triangles.push_back({a, c, d});
      } else {
        s.triangles.push_back({a, c, b});
        s.triangles.push_back({a, d, c});
      }
    }
  return s;
}

/// Two unit vectors across `axis` (unit): `reference` made orthogonal to it, and axis × that.
inline void across(const Vec3& axis, const Vec3& reference, Vec3& u, Vec3& w) {
  u = (reference - reference.dot(axis) * axis).normalized();
  w = axis.cross(u);
}

/// A UV sphere: poles on `axis` (unit), `bands` latitude bands (even: a ring on the equator),
/// `segments` points a ring, the first of each ring towards `reference`; normals outward.
inline TriangleSurface uvSphere(const Vec3& centre, double radius, const Vec3& axis, int bands,
                                int segments, const Vec3& reference, std::string name) {
  TriangleSurface s;
  s.name = std::move(name);
  Vec3 u, w;
  across(axis, reference, u, w);
  s.points.push_back(centre + radius * axis);  // north pole
  for (int j = 1; j < bands; ++j) {
    const double theta = std::numbers::pi * j / bands;
    for (int i = 0; i < segments; ++i) {
      const double phi = 2 * std::numbers::pi * i / segments;
      s.points.push_back(centre +
                         radius * (std::cos(theta) * axis +
                                   std::sin(theta) * (std::cos(phi) * u + std::sin(phi) * w)));
    }
  }
  s.points.push_back(centre - radius * axis);  // south pole
  const Index south = Index(s.points.size() - 1);
  auto ring = [&](int j, int i) { return Index(1 + (j - 1) * segments + (i % segments)); };
  for (int i = 0; i < segments; ++i) s.triangles.push_back({0, ring(1, i), ring(1, i + 1)});
  for (int j = 1; j + 1 < bands; ++j)
    for (int i = 0; i < segments; ++i) {
      const Index a = ring(j, i), b = ring(j + 1, i), c = ring(j + 1, i + 1), d = ring(j, i + 1);
      s.triangles.push_back({a, b, c});
      s.triangles.push_back({a, c, d});
    }
  for (int i = 0; i < segments; ++i)
    s.triangles.push_back({south, ring(bands - 1, i + 1), ring(bands - 1, i)});
  return s;
}

/// The icosphere of tools/mesh (20 · 4^levels triangles) scaled by `radii` along the columns of
/// `axes` (orthonormal) about `centre`: an ellipsoid; normals outward.
inline TriangleSurface ellipsoid(const Vec3& centre, const Mat3& axes, const Vec3& radii,
                                 int levels, std::string name) {
  const tools::mesh::SurfaceMesh m = tools::mesh::icosphere(levels);
  TriangleSurface s;
  s.name = std::move(name);
  for (const auto& p : m.points)
    s.points.push_back(centre + axes * Vec3(radii[0] * p[0], radii[1] * p[1], radii[2] * p[2]));
  for (const auto& t : m.triangles) s.triangles.push_back({Index(t[0]), Index(t[1]), Index(t[2])});
  return s;
}

/// A closed tube (a prism with `segments` sides and flat caps) of `radius` from a to b, a line of
/// its vertices towards `reference` (across the axis); normals outward.
inline TriangleSurface tube(const Vec3& a, const Vec3& b, double radius, int segments,
                            const Vec3& reference, std::string name) {
  TriangleSurface s;
  s.name = std::move(name);
  const Vec3 axis = (b - a).normalized();
  Vec3 u, w;
  across(axis, reference, u, w);
  for (const Vec3& end : {a, b})
    for (int i = 0; i < segments; ++i) {
      const double phi = 2 * std::numbers::pi * i / segments;
      s.points.push_back(end + radius * (std::cos(phi) * u + std::sin(phi) * w));
    }
  s.points.push_back(a);
  s.points.push_back(b);
  const Index ca = Index(2 * segments), cb = ca + 1;
  auto at = [&](int end, int i) { return Index(end * segments + (i % segments)); };
  for (int i = 0; i < segments; ++i) {
    // Around the axis (u → w) and along it: outward.
    s.triangles.push_back({at(0, i), at(0, i + 1), at(1, i + 1)});
    s.triangles.push_back({at(0, i), at(1, i + 1), at(1, i)});
    s.triangles.push_back({ca, at(0, i + 1), at(0, i)});
    s.triangles.push_back({cb, at(1, i), at(1, i + 1)});
  }
  return s;
}

/// A flat annulus in the plane z = height around the z axis through (cx, cy): radii inner <
/// outer, `segments` around, `rings` across; normals +z. A bone plate with a round hole.
inline TriangleSurface annulus(double cx, double cy, double height, double inner, double outer,
                               int segments, int rings, std::string name) {
  TriangleSurface s;
  s.name = std::move(name);
  for (int j = 0; j <= rings; ++j) {
    const double r = inner + (outer - inner) * j / rings;
    for (int i = 0; i < segments; ++i) {
      const double phi = 2 * std::numbers::pi * i / segments;
      s.points.push_back(Vec3(cx + r * std::cos(phi), cy + r * std::sin(phi), height));
    }
  }
  auto at = [&](int j, int i) { return Index(j * segments + (i % segments)); };
  for (int j = 0; j < rings; ++j)
    for (int i = 0; i < segments; ++i) {
      s.triangles.push_back({at(j, i), at(j + 1, i), at(j + 1, i + 1)});
      s.triangles.push_back({at(j, i), at(j + 1, i + 1), at(j, i + 1)});
    }
  return s;
}

/// The rectangle corner + [0, 1] e1 + [0, 1] e2 as two triangles (normal e1 × e2).
inline TriangleSurface rectangle(const Vec3& corner, const Vec3& e1, const Vec3& e2,
                                 std::string name) {
  TriangleSurface s;
  s.name = std::move(name);
  s.points = {corner, corner + e1, corner + e1 + e2, corner + e2};
  s.triangles = {{0, 1, 2}, {0, 2, 3}};
  return s;
}

/// `n` random triangles in the unit cube (each within about `size` of its first vertex).
inline TriangleSurface triangleSoup(int n, double size, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> unit(0, 1), side(-size, size);
  TriangleSurface s;
  s.name = "soup";
  for (int i = 0; i < n; ++i) {
    const Vec3 a(unit(random), unit(random), unit(random));
    s.points.push_back(a);
    s.points.push_back(a + Vec3(side(random), side(random), side(random)));
    s.points.push_back(a + Vec3(side(random), side(random), side(random)));
    const Index k = Index(3 * i);
    s.triangles.push_back({k, k + 1, k + 2});
  }
  return s;
}

/// The same surface with every triangle reversed.
inline TriangleSurface reversed(TriangleSurface s) {
  for (Triangle& t : s.triangles) std::swap(t[1], t[2]);
  return s;
}

/// The triangles of a Gmsh surface file (m), named `name`; a test failure when it cannot be read.
inline TriangleSurface readSurface(const std::string& path, std::string name) {
  components::MeshData mesh;
  std::string error;
  EXPECT_TRUE(components::readGmshFile(path, mesh, error)) << error;
  TriangleSurface s;
  s.name = std::move(name);
  s.points = mesh.positions;
  s.triangles = mesh.triangles;
  return s;
}

/// The static anatomy of the shipped dataset DS1 (scenes/datasets/DS1/DS1.scn): patient 1's skin
/// (skin.msh: the scene has no Skin node yet), ribs and vessels, and DS1's tumour.
inline PlanningGeometry ds1Geometry() {
  const std::string patient = std::string(HAYSTACK_SCENES_DIR) + "/datasets/patient1/";
  PlanningGeometry g;
  g.skin = readSurface(patient + "skin.msh", "/Skin/surface");
  g.target = readSurface(std::string(HAYSTACK_SCENES_DIR) + "/datasets/DS1/tumour.msh",
                         "/Liver/Tumour/surface");
  g.bones.push_back(readSurface(patient + "ribs.msh", "/Ribs/surface"));
  g.vessels.push_back(readSurface(patient + "portal_vein.msh", "/Liver/PortalVein/surface"));
  g.vessels.push_back(readSurface(patient + "hepatic_veins.msh", "/Liver/HepaticVeins/surface"));
  g.vessels.push_back(readSurface(patient + "vena_cava.msh", "/Liver/VenaCava/surface"));
  return g;
}

}  // namespace haystack::planning::testing
