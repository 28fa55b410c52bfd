#pragma once

// Checks of tetrahedral meshes for the mesh tests, written independently of tools/mesh/ (the
// generator's own quality code) so that one does not vouch for the other.

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "components/topology/topology_algorithms.h"
#include "components/topology/topology_container.h"
#include "framework/scene.h"
#include "tests/test_support.h"
#include "tools/mesh/tet_mesh.h"

namespace haystack::testing {

struct TetQuality {
  double min_radius_ratio = 1;  // 3 r_in / r_circ, 1 for the regular tetrahedron
  double mean_radius_ratio = 0;
  double min_dihedral_deg = 180;
  double min_volume = 0;  // m³, smallest signed volume
  double volume = 0;      // m³, total
};

inline TetQuality tetQuality(const std::vector<Vec3>& p, const std::vector<Tetrahedron>& tets) {
  TetQuality q;
  q.min_volume = tets.empty() ? 0 : 1e300;
  double sum = 0;
  for (const Tetrahedron& t : tets) {
    const std::array<Vec3, 4> v = {p[t[0]], p[t[1]], p[t[2]], p[t[3]]};
    const double volume = components::signedVolume(v[0], v[1], v[2], v[3]);
    q.min_volume = std::min(q.min_volume, volume);
    q.volume += volume;
    // Outward face normals, face k opposite vertex k.
    std::array<Vec3, 4> n;
    double area = 0;
    for (int k = 0; k < 4; ++k) {
      const auto& f = components::kTetrahedronFaces[k];
      n[k] = (v[f[1]] - v[f[0]]).cross(v[f[2]] - v[f[0]]);
      area += n[k].norm() / 2;
    }
    for (int k = 0; k < 4; ++k)
      for (int l = k + 1; l < 4; ++l) {
        const double c = std::clamp(n[k].normalized().dot(n[l].normalized()), -1.0, 1.0);
        q.min_dihedral_deg =
            std::min(q.min_dihedral_deg, 180 - std::acos(c) * 180 / std::numbers::pi);
      }
    // Circumcentre: solves 2 (v_i - v_0) · c = |v_i|² - |v_0|².
    Eigen::Matrix3d a;
    Eigen::Vector3d b;
    for (int i = 1; i < 4; ++i) {
      a.row(i - 1) = 2 * (v[i] - v[0]).transpose();
      b(i - 1) = v[i].squaredNorm() - v[0].squaredNorm();
    }
    const Vec3 centre = a.fullPivLu().solve(b);
    const double r_circ = (centre - v[0]).norm();
    const double r_in = 3 * std::abs(volume) / area;
    const double rho = 3 * r_in / r_circ;
    q.min_radius_ratio = std::min(q.min_radius_ratio, rho);
    sum += rho;
  }
  q.mean_radius_ratio = tets.empty() ? 0 : sum / tets.size();
  return q;
}

/// Edges of `triangles` not shared by exactly two of them.
inline std::size_t openEdges(const std::vector<Triangle>& triangles) {
  std::map<std::pair<Index, Index>, int> count;
  for (const Triangle& t : triangles)
    for (int j = 0; j < 3; ++j)
      ++count[{std::min(t[j], t[(j + 1) % 3]), std::max(t[j], t[(j + 1) % 3])}];
  std::size_t open = 0;
  for (const auto& [edge, n] : count) open += n != 2;
  return open;
}

/// Volume enclosed by a triangle surface (positive when its normals point outward), m³.
inline double enclosedVolume(const std::vector<Vec3>& p, const std::vector<Triangle>& triangles) {
  double v = 0;
  for (const Triangle& t : triangles) v += p[t[0]].dot(p[t[1]].cross(p[t[2]])) / 6;
  return v;
}

/// A scene loading the Gmsh `file` (relative to the scene's folder) into a topology "topology"
/// of class `topology`.
inline SceneGraphBuilder gmshScene(const std::string& file, const std::string& topology) {
  SceneGraphBuilder scene;
  scene.root().add("MeshGmshLoader", "loader").set("filename", file);
  scene.root().add(topology, "topology").set("src", "@loader");
  return scene;
}
/// `file` into a TetrahedronSetTopologyContainer.
inline SceneGraphBuilder volumeScene(const std::string& file) {
  return gmshScene(file, "TetrahedronSetTopologyContainer");
}
/// `file` into a MeshTopology.
inline SceneGraphBuilder surfaceScene(const std::string& file) {
  return gmshScene(file, "MeshTopology");
}

inline components::TopologyContainer& topologyOf(Scene& scene) {
  auto* topology =
      dynamic_cast<components::TopologyContainer*>(scene.root().findComponent("topology"));
  if (!topology) throw std::runtime_error("no topology in the scene");
  return *topology;
}

/// The checks every generated volume mesh passes: count within ±20% of `target`, no inverted or
/// degenerate tetrahedron, quality bounds, a closed outward boundary enclosing the volume, and a
/// surface file (if given) holding exactly that boundary.
/// `min_radius_ratio`: the bound on the worst element (0.2 for the shipped meshes).
inline void expectGoodMesh(const components::TopologyContainer& volume, std::size_t target,
                           const components::TopologyContainer* surface,
                           double min_radius_ratio = 0.2) {
  const auto& p = volume.positions();
  const auto& tets = volume.tetrahedra();
  EXPECT_GE(tets.size(), 0.8 * target);
  EXPECT_LE(tets.size(), 1.2 * target);
  const TetQuality q = tetQuality(p, tets);
  // Degenerate: a volume far under that of a regular tetrahedron of the mean size.
  const double mean_volume = q.volume / tets.size();
  EXPECT_GT(q.min_volume, 0.01 * mean_volume) << "inverted or degenerate tetrahedra";
  EXPECT_GT(q.min_radius_ratio, min_radius_ratio);
  EXPECT_GT(q.mean_radius_ratio, 0.7);
  EXPECT_GT(q.min_dihedral_deg, 8.0);
  const auto& boundary = volume.boundaryTriangles();
  EXPECT_EQ(openEdges(boundary), 0u) << "the boundary is not closed";
  EXPECT_NEAR(enclosedVolume(p, boundary), q.volume, 1e-9 * q.volume);
  if (!surface) return;
  EXPECT_EQ(surface->triangles().size(), boundary.size());
  EXPECT_EQ(openEdges(surface->triangles()), 0u);
  EXPECT_NEAR(enclosedVolume(surface->positions(), surface->triangles()), q.volume,
              1e-9 * q.volume);
  // Its points are the boundary's points, exactly (17 digits): a mapping finds them on the faces.
  std::vector<bool> on_boundary(p.size(), false);
  for (const Triangle& t : boundary)
    for (Index v : t) on_boundary[v] = true;
  std::vector<Vec3> expected, actual = surface->positions();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (on_boundary[i]) expected.push_back(p[i]);
  std::sort(expected.begin(), expected.end(), tools::mesh::LexicographicLess());
  std::sort(actual.begin(), actual.end(), tools::mesh::LexicographicLess());
  EXPECT_EQ(actual, expected);
}

}  // namespace haystack::testing
