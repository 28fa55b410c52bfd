#include "tools/mesh/wall_shell.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "tools/mesh/surface_volume_mesher.h"

namespace haystack::tools::mesh {

namespace {

constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", v);
  return text;
}
std::string where(const Vec3& p) {
  return "(" + number(p.x()) + ", " + number(p.y()) + ", " + number(p.z()) + ") m";
}

void requireValidIndices(const SurfaceMesh& skin) {
  if (skin.triangles.empty()) throw WallShellError("the skin has no triangles");
  if (const std::string error = triangleIndexError(skin); !error.empty())
    throw WallShellError("the skin: " + error);
}

/// The skin's used vertices (in input order) and its triangles renumbered onto them.
struct CompactSkin {
  std::vector<Vec3> points;  // (n x 3), m
  std::vector<Tri> triangles;
};
CompactSkin compact(const SurfaceMesh& skin) {
  std::vector<std::size_t> index(skin.points.size(), kNone);
  for (const Tri& t : skin.triangles)
    for (std::size_t v : t) index[v] = 0;
  CompactSkin out;
  for (std::size_t i = 0; i < skin.points.size(); ++i)
    if (index[i] != kNone) {
      index[i] = out.points.size();
      out.points.push_back(skin.points[i]);
    }
  for (const Tri& t : skin.triangles)
    out.triangles.push_back({index[t[0]], index[t[1]], index[t[2]]});
  return out;
}

/// The directed edges (a → b, as the triangles run) that have no opposite (b → a): the boundary,
/// each oriented as its triangle runs. Throws when an edge is used twice in one direction (more
/// than two triangles on an edge, or an inconsistent orientation).
std::set<std::pair<std::size_t, std::size_t>> boundaryEdges(const CompactSkin& skin) {
  std::set<std::pair<std::size_t, std::size_t>> directed;
  for (const Tri& t : skin.triangles)
    for (int j = 0; j < 3; ++j) {
      const std::size_t a = t[j], b = t[(j + 1) % 3];
      if (!directed.emplace(a, b).second)
        throw WallShellError(
            "the skin's edge at " + where(0.5 * (skin.points[a] + skin.points[b])) +
            " has more than two triangles, or two that are oriented inconsistently");
    }
  std::set<std::pair<std::size_t, std::size_t>> boundary;
  for (const auto& [a, b] : directed)
    if (!directed.count({b, a})) boundary.emplace(a, b);
  return boundary;
}

/// Unit vertex normals as the triangles' orientation gives them (area-weighted), then averaged
/// with their neighbours' `passes` times so that the offset follows the skin's shape rather
/// than its triangles' noise.
std::vector<Vec3> smoothedNormals(const CompactSkin& skin, int passes) {
  const std::size_t n = skin.points.size();
  std::vector<Vec3> normal(n, Vec3::Zero());
  std::vector<std::vector<std::size_t>> neighbours(n);
  for (const Tri& t : skin.triangles) {
    const Vec3& a = skin.points[t[0]];
    const Vec3 area = (skin.points[t[1]] - a).cross(skin.points[t[2]] - a);  // 2 × area × normal
    for (int j = 0; j < 3; ++j) {
      normal[t[j]] += area;
      // Both others: at the boundary, a vertex is the next one of only one of its neighbours.
      neighbours[t[j]].push_back(t[(j + 1) % 3]);
      neighbours[t[j]].push_back(t[(j + 2) % 3]);
    }
  }
  for (auto& around : neighbours) {
    std::sort(around.begin(), around.end());
    around.erase(std::unique(around.begin(), around.end()), around.end());
  }
  auto normalise = [&](std::vector<Vec3>& field) {
    for (std::size_t i = 0; i < n; ++i) {
      const double length = field[i].norm();
      if (!(length > 0))
        throw WallShellError("the skin's normals cancel at " + where(skin.points[i]) +
                             " (a fold or a flat spike in the skin)");
      field[i] /= length;
    }
  };
  normalise(normal);
  for (int pass = 0; pass < passes; ++pass) {
    std::vector<Vec3> next = normal;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j : neighbours[i]) next[i] += normal[j];
    normalise(next);
    normal = std::move(next);
  }
  return normal;
}

double meanEdgeLength(const CompactSkin& skin,
                      const std::set<std::pair<std::size_t, std::size_t>>* edges) {
  double sum = 0;
  std::size_t count = 0;
  auto add = [&](std::size_t a, std::size_t b) {
    sum += (skin.points[a] - skin.points[b]).norm();
    ++count;
  };
  if (edges) {
    for (const auto& [a, b] : *edges) add(a, b);
  } else {
    for (const Tri& t : skin.triangles)
      for (int j = 0; j < 3; ++j) add(t[j], t[(j + 1) % 3]);
  }
  return count ? sum / count : 0;
}

}  // namespace

SurfaceMesh skinPatch(const SurfaceMesh& skin, const Vec3& centre, double radius) {
  if (!(radius > 0) || !std::isfinite(radius))
    throw WallShellError("the skin patch's radius must be > 0 m, not " + number(radius));
  requireValidIndices(skin);
  const Vec3 c = centre;
  // The skin vertex nearest the centre (over all the triangles' vertices).
  std::size_t nearest = kNone;
  double best = std::numeric_limits<double>::infinity();
  for (const Tri& t : skin.triangles)
    for (std::size_t v : t)
      if (const double d = (skin.points[v] - c).squaredNorm(); d < best) best = d, nearest = v;

  // Cut along the sphere |x - c| = radius through the triangles, not along their edges: a rim
  // of edges is jagged, and the wall's band along it would be full of slivers. phi < 0 inside;
  // a vertex within a fifth of its shortest edge of the sphere counts as on it (phi = 0), so no
  // cut lands near a vertex and makes a sliver.
  std::vector<double> phi(skin.points.size(), 0);
  std::vector<double> shortest(skin.points.size(), std::numeric_limits<double>::infinity());
  for (const Tri& t : skin.triangles)
    for (int j = 0; j < 3; ++j) {
      const double l = (skin.points[t[j]] - skin.points[t[(j + 1) % 3]]).norm();
      shortest[t[j]] = std::min(shortest[t[j]], l);
      shortest[t[(j + 1) % 3]] = std::min(shortest[t[(j + 1) % 3]], l);
    }
  for (std::size_t v = 0; v < skin.points.size(); ++v) {
    phi[v] = (skin.points[v] - c).norm() - radius;
    if (std::abs(phi[v]) < 0.2 * shortest[v]) phi[v] = 0;
  }
  SurfaceMesh cut;
  cut.points = skin.points;
  std::map<std::pair<std::size_t, std::size_t>, std::size_t> crossing;  // edge → new point
  auto crossingOf = [&](std::size_t a, std::size_t b) {
    const auto key = std::minmax(a, b);
    auto [it, added] = crossing.emplace(key, cut.points.size());
    if (added) {
      const double s = phi[a] / (phi[a] - phi[b]);
      cut.points.push_back({skin.points[a][0] + s * (skin.points[b][0] - skin.points[a][0]),
                            skin.points[a][1] + s * (skin.points[b][1] - skin.points[a][1]),
                            skin.points[a][2] + s * (skin.points[b][2] - skin.points[a][2])});
    }
    return it->second;
  };
  for (const Tri& t : skin.triangles) {
    // The part of the triangle inside: its inside and on vertices and the crossings of its
    // edges, in order round the triangle (so with its orientation), fanned.
    std::vector<std::size_t> polygon;
    for (int j = 0; j < 3; ++j) {
      const std::size_t a = t[j], b = t[(j + 1) % 3];
      if (phi[a] <= 0) polygon.push_back(a);
      if ((phi[a] < 0 && phi[b] > 0) || (phi[a] > 0 && phi[b] < 0))
        polygon.push_back(crossingOf(a, b));
    }
    bool strictly_inside = false;
    for (std::size_t v : t) strictly_inside |= phi[v] < 0;
    if (!strictly_inside || polygon.size() < 3) continue;
    for (std::size_t k = 1; k + 1 < polygon.size(); ++k)
      cut.triangles.push_back({polygon[0], polygon[k], polygon[k + 1]});
  }

  std::map<std::pair<std::size_t, std::size_t>, std::vector<std::size_t>> edge_triangles;
  std::vector<std::size_t> seeds;
  for (std::size_t f = 0; f < cut.triangles.size(); ++f) {
    const Tri& t = cut.triangles[f];
    if (t[0] == nearest || t[1] == nearest || t[2] == nearest) seeds.push_back(f);
    for (int j = 0; j < 3; ++j) edge_triangles[std::minmax(t[j], t[(j + 1) % 3])].push_back(f);
  }
  if (seeds.empty())
    throw WallShellError("no skin lies within " + number(radius) + " m of " + where(c) +
                         " around the skin's nearest vertex " + where(skin.points[nearest]));
  // Flood over shared edges from the triangles at the nearest vertex.
  std::vector<bool> in_patch(cut.triangles.size(), false);
  std::vector<std::size_t> stack = seeds;
  for (std::size_t f : seeds) in_patch[f] = true;
  while (!stack.empty()) {
    const Tri& t = cut.triangles[stack.back()];
    stack.pop_back();
    for (int j = 0; j < 3; ++j)
      for (std::size_t g : edge_triangles.at(std::minmax(t[j], t[(j + 1) % 3])))
        if (!in_patch[g]) in_patch[g] = true, stack.push_back(g);
  }
  SurfaceMesh patch;
  for (std::size_t f = 0; f < cut.triangles.size(); ++f)
    if (in_patch[f]) patch.triangles.push_back(cut.triangles[f]);
  // Renumber onto the used vertices, in their order (the skin's, then the cut's new points).
  std::vector<std::size_t> index(cut.points.size(), kNone);
  for (const Tri& t : patch.triangles)
    for (std::size_t v : t) index[v] = 0;
  for (std::size_t i = 0; i < cut.points.size(); ++i)
    if (index[i] != kNone) {
      index[i] = patch.points.size();
      patch.points.push_back(cut.points[i]);
    }
  for (Tri& t : patch.triangles)
    for (std::size_t& v : t) v = index[v];
  return patch;
}

SurfaceMesh wallShell(const SurfaceMesh& input, double thickness, const Vec3& inside,
                      WallShellReport* report) {
  if (!(thickness > 0) || !std::isfinite(thickness))
    throw WallShellError("the wall's thickness must be > 0 m, not " + number(thickness));
  requireValidIndices(input);
  const CompactSkin skin = compact(input);
  const std::size_t n = skin.points.size();
  const auto boundary = boundaryEdges(skin);
  // Averaging over about `thickness`: one pass per edge length, a few at most.
  const int passes =
      std::clamp(int(std::ceil(thickness / meanEdgeLength(skin, nullptr) - 1e-9)), 1, 10);
  std::vector<Vec3> direction = smoothedNormals(skin, passes);

  // Which way is the body: decided at the skin vertex nearest `inside`.
  const Vec3 body = inside;
  std::size_t nearest = 0;
  for (std::size_t i = 1; i < n; ++i)
    if ((skin.points[i] - body).squaredNorm() < (skin.points[nearest] - body).squaredNorm())
      nearest = i;
  const double side = (body - skin.points[nearest]).dot(direction[nearest]);
  if (side == 0)
    throw WallShellError("the point inside the body, " + where(body) +
                         ", lies on the skin's tangent plane at " + where(skin.points[nearest]) +
                         ": which side is the body is undecided");
  const bool normals_into_body = side > 0;
  if (!normals_into_body)
    for (Vec3& d : direction) d = -d;

  // Each vertex's depth: the thickness, thinned where the copy folds (the skin curves more
  // tightly than the thickness there: a navel, a crease between a fold of fat and the body).
  // The vertices of a copied triangle turned by more than 60° against its original lose 30 % at
  // a time, and the depth may grow by at most a fifth of the distance along the skin (a taper
  // of 1 in 5: steeper, the inner surface creases and Gmsh cannot remesh it), until no triangle
  // turns so far or the wall would be thinner than kMinDepthFraction of the thickness.
  constexpr double kMinDepthFraction = 0.2;
  constexpr double kTaper = 0.2;
  constexpr double kMinCosine = 0.5;
  std::vector<double> depth(n, thickness);
  std::vector<std::pair<std::size_t, std::size_t>> edges;
  for (const Tri& t : skin.triangles)
    for (int j = 0; j < 3; ++j) edges.emplace_back(t[j], t[(j + 1) % 3]);
  std::vector<Vec3> copy(n);
  std::size_t folded = 0;
  double worst = 1;
  Vec3 worst_at = Vec3::Zero();
  for (;;) {
    for (std::size_t i = 0; i < n; ++i) copy[i] = skin.points[i] + depth[i] * direction[i];
    // A copied triangle whose normal turns against its original's has folded over.
    folded = 0;
    worst = 1;
    std::vector<bool> thin(n, false);
    for (const Tri& t : skin.triangles) {
      const Vec3 before =
          (skin.points[t[1]] - skin.points[t[0]]).cross(skin.points[t[2]] - skin.points[t[0]]);
      const Vec3 after = (copy[t[1]] - copy[t[0]]).cross(copy[t[2]] - copy[t[0]]);
      const double length = before.norm() * after.norm();
      const double cosine = length > 0 ? before.dot(after) / length : -1;
      if (cosine > kMinCosine) continue;
      ++folded;
      for (std::size_t v : t) thin[v] = true;
      if (cosine < worst) {
        worst = cosine;
        worst_at = (skin.points[t[0]] + skin.points[t[1]] + skin.points[t[2]]) / 3;
      }
    }
    if (folded == 0) break;
    bool too_thin = false;
    for (std::size_t i = 0; i < n; ++i)
      if (thin[i]) {
        depth[i] *= 0.7;
        too_thin |= depth[i] < kMinDepthFraction * thickness;
      }
    if (too_thin)
      throw WallShellError(
          "the wall's inner surface folds: moving the skin inwards turns " +
          std::to_string(folded) + " of its triangles by more than 60°, the worst at " +
          where(worst_at) + ", even with the wall thinned there to " +
          number(kMinDepthFraction * thickness) +
          " m (a fifth of the thickness): the skin's radius of curvature is smaller still (a "
          "spike or a crease in the surface)");
    // The taper: relax d_i = min(d_i, d_j + kTaper |p_i - p_j|) over the edges to a fixed point.
    for (bool changed = true; changed;) {
      changed = false;
      for (const auto& [a, b] : edges) {
        const double length = kTaper * (skin.points[a] - skin.points[b]).norm();
        if (depth[a] > depth[b] + length) depth[a] = depth[b] + length, changed = true;
        if (depth[b] > depth[a] + length) depth[b] = depth[a] + length, changed = true;
      }
    }
  }
  if (report) {
    *report = {};
    report->min_thickness = thickness;
    for (std::size_t i = 0; i < n; ++i)
      if (depth[i] < thickness) {
        ++report->thinned_vertices;
        if (depth[i] < report->min_thickness) {
          report->min_thickness = depth[i];
          report->thinnest_at = {skin.points[i].x(), skin.points[i].y(), skin.points[i].z()};
        }
      }
  }

  SurfaceMesh shell;
  for (const Vec3& p : skin.points) shell.points.push_back({p.x(), p.y(), p.z()});
  for (const Vec3& p : copy) shell.points.push_back({p.x(), p.y(), p.z()});
  // The skin faces out of the wall, away from the body; its copy faces into the body.
  auto outwards = [&](const Tri& t) { return normals_into_body ? Tri{t[0], t[2], t[1]} : t; };
  for (const Tri& t : skin.triangles) {
    const Tri outer = outwards(t);
    shell.triangles.push_back(outer);
    shell.triangles.push_back({outer[0] + n, outer[2] + n, outer[1] + n});
  }
  // The band: layers about as tall as the boundary's edges are long, so that its triangles are
  // not slivers. Layer 0 is the skin, layer `layers` the copy.
  const int layers =
      boundary.empty() ? 1
                       : std::max(1, int(std::lround(thickness / meanEdgeLength(skin, &boundary))));
  std::map<std::pair<std::size_t, int>, std::size_t> layer_vertex;
  auto vertex = [&](std::size_t i, int layer) -> std::size_t {
    if (layer == 0) return i;
    if (layer == layers) return i + n;
    auto [it, inserted] = layer_vertex.try_emplace({i, layer}, shell.points.size());
    if (inserted) {
      const Vec3 p = skin.points[i] + (depth[i] * layer / layers) * direction[i];
      shell.points.push_back({p.x(), p.y(), p.z()});
    }
    return it->second;
  };
  for (const Tri& t : skin.triangles)
    for (int j = 0; j < 3; ++j) {
      if (!boundary.count({t[j], t[(j + 1) % 3]})) continue;
      // The edge u → v as the outward skin triangle runs; the band runs it v → u.
      const std::size_t u = normals_into_body ? t[(j + 1) % 3] : t[j];
      const std::size_t v = normals_into_body ? t[j] : t[(j + 1) % 3];
      for (int k = 0; k < layers; ++k) {
        const std::size_t u0 = vertex(u, k), v0 = vertex(v, k);
        const std::size_t u1 = vertex(u, k + 1), v1 = vertex(v, k + 1);
        shell.triangles.push_back({v0, u0, u1});
        shell.triangles.push_back({v0, u1, v1});
      }
    }
  if (const double volume = enclosedVolume(shell); !(volume > 0))
    throw WallShellError("the wall's surface encloses no volume (" + number(volume) +
                         " m³): the skin's copy crosses the skin");
  return shell;
}

}  // namespace haystack::tools::mesh
