#include "tools/mesh/surface_repair.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <string>
#include <tuple>
#include <unordered_map>
#include <utility>

namespace haystack::tools::mesh {

namespace {

constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }
Vec3 lerp(const Vec3& a, const Vec3& b, double t) {
  return {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])};
}
/// Signed volume of the tetrahedron (a, b, c, d) times 6.
double orient(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return dot(cross(sub(b, a), sub(c, a)), sub(d, a));
}

/// "1,204".
std::string count(std::size_t n) {
  std::string digits = std::to_string(n);
  for (int i = static_cast<int>(digits.size()) - 3; i > 0; i -= 3) digits.insert(i, ",");
  return digits;
}
std::string counted(std::size_t n, const char* one, const char* many) {
  return count(n) + " " + (n == 1 ? one : many);
}
std::string at(const Vec3& p) {
  char text[96];
  std::snprintf(text, sizeof text, "(%.4g, %.4g, %.4g) m", p[0], p[1], p[2]);
  return text;
}
std::string millimetres(double metres) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g mm", metres * 1e3);
  return text;
}
/// "5 and 9", "3, 4 and 7", or "3 to 40" when there are many.
std::string sizeList(std::vector<std::size_t> sizes) {
  std::sort(sizes.begin(), sizes.end());
  if (sizes.front() == sizes.back()) return count(sizes.front());
  if (sizes.size() > 4) return count(sizes.front()) + " to " + count(sizes.back());
  std::string text;
  for (std::size_t i = 0; i < sizes.size(); ++i)
    text += (i == 0 ? "" : i + 1 == sizes.size() ? " and " : ", ") + count(sizes[i]);
  return text;
}

struct UnionFind {
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  std::size_t find(std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  /// Joins the sets of a and b; the smaller index is the root.
  void join(std::size_t a, std::size_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
  std::vector<std::size_t> parent;
};

/// The surface being repaired; `origin` numbers each triangle as the input does (kNone for the
/// triangles the repairs add), for messages.
struct Work {
  std::vector<Vec3> points;
  std::vector<Tri> triangles;
  std::vector<std::size_t> origin;

  /// Keeps the triangles whose `keep` is true, in order.
  void keepTriangles(const std::vector<bool>& keep) {
    std::size_t n = 0;
    for (std::size_t t = 0; t < triangles.size(); ++t)
      if (keep[t]) {
        triangles[n] = triangles[t];
        origin[n++] = origin[t];
      }
    triangles.resize(n);
    origin.resize(n);
  }
  std::string name(std::size_t t) const {
    return origin[t] == kNone ? "a triangle filling a hole" : "triangle " + count(origin[t]);
  }
};

/// One use of an undirected edge {lo, hi} by a triangle, `forward` when it runs lo → hi.
struct EdgeUse {
  std::size_t lo, hi, triangle;
  bool forward;
};

/// The edge uses of `triangles`, grouped by edge (sorted by lo, hi, triangle).
std::vector<EdgeUse> edgeUses(const std::vector<Tri>& triangles) {
  std::vector<EdgeUse> uses;
  uses.reserve(3 * triangles.size());
  for (std::size_t t = 0; t < triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const std::size_t a = triangles[t][k], b = triangles[t][(k + 1) % 3];
      uses.push_back({std::min(a, b), std::max(a, b), t, a < b});
    }
  std::sort(uses.begin(), uses.end(), [](const EdgeUse& x, const EdgeUse& y) {
    return std::tie(x.lo, x.hi, x.triangle) < std::tie(y.lo, y.hi, y.triangle);
  });
  return uses;
}

/// Calls `f(first, end)` for each run of uses of one edge.
template <class F>
void forEachEdge(const std::vector<EdgeUse>& uses, F f) {
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t j = i + 1;
    while (j < uses.size() && uses[j].lo == uses[i].lo && uses[j].hi == uses[i].hi) ++j;
    f(i, j);
    i = j;
  }
}

void checkInput(const SurfaceMesh& in) {
  for (std::size_t t = 0; t < in.triangles.size(); ++t)
    for (std::size_t v : in.triangles[t]) {
      if (v >= in.points.size())
        throw SurfaceDefect("triangle " + count(t) + " refers to vertex " + count(v) +
                            ", but there are " + counted(in.points.size(), "vertex", "vertices"));
      for (double c : in.points[v])
        if (!std::isfinite(c))
          throw SurfaceDefect("vertex " + count(v) +
                              " has a coordinate that is not a finite number");
    }
}

/// Joins the used points within `tolerance` of each other (grid hashing, cells of twice the
/// tolerance so that a point's neighbours are in the 2 x 2 x 2 cells its tolerance box touches);
/// each joined set takes the position of its lowest-numbered point. Returns how many points were
/// joined into another.
std::size_t weld(Work& w, double tolerance) {
  std::vector<bool> used(w.points.size(), false);
  for (const Tri& t : w.triangles)
    for (std::size_t v : t) used[v] = true;
  UnionFind sets(w.points.size());
  if (tolerance > 0) {
    const double cell = 2 * tolerance;
    struct Key {
      std::int64_t i, j, k;
      bool operator==(const Key& o) const { return i == o.i && j == o.j && k == o.k; }
    };
    struct KeyHash {
      std::size_t operator()(const Key& key) const {
        std::uint64_t h = 1469598103934665603ULL;
        for (std::int64_t c : {key.i, key.j, key.k})
          h = (h ^ static_cast<std::uint64_t>(c)) * 1099511628211ULL;
        return static_cast<std::size_t>(h);
      }
    };
    auto index = [&](double c) {
      const double q = std::floor(c / cell);
      if (std::abs(q) > 1e15)
        throw SurfaceDefect("a coordinate of " + std::to_string(c) +
                            " m is too large for the weld tolerance of " +
                            std::to_string(tolerance) + " m");
      return static_cast<std::int64_t>(q);
    };
    // Each cell holds a list of its points, linked through `next`.
    std::unordered_map<Key, std::size_t, KeyHash> head;
    head.reserve(w.points.size());
    std::vector<std::size_t> next(w.points.size(), kNone);
    for (std::size_t v = 0; v < w.points.size(); ++v) {
      if (!used[v]) continue;
      const Vec3& p = w.points[v];
      std::int64_t lo[3], hi[3];
      for (int k = 0; k < 3; ++k) {
        lo[k] = index(p[k] - tolerance);
        hi[k] = index(p[k] + tolerance);
      }
      for (std::int64_t i = lo[0]; i <= hi[0]; ++i)
        for (std::int64_t j = lo[1]; j <= hi[1]; ++j)
          for (std::int64_t k = lo[2]; k <= hi[2]; ++k) {
            auto it = head.find({i, j, k});
            if (it == head.end()) continue;
            for (std::size_t u = it->second; u != kNone; u = next[u])
              if (norm(sub(w.points[u], p)) <= tolerance) sets.join(u, v);
          }
      auto [it, inserted] = head.emplace(Key{index(p[0]), index(p[1]), index(p[2])}, v);
      if (!inserted) {
        next[v] = it->second;
        it->second = v;
      }
    }
  } else {
    std::vector<std::size_t> order;
    for (std::size_t v = 0; v < w.points.size(); ++v)
      if (used[v]) order.push_back(v);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      const Vec3 &pa = w.points[a], &pb = w.points[b];
      return LexicographicLess()(pa, pb) || (pa == pb && a < b);
    });
    for (std::size_t i = 1; i < order.size(); ++i)
      if (w.points[order[i]] == w.points[order[i - 1]]) sets.join(order[i], order[i - 1]);
  }
  std::size_t joined = 0;
  for (std::size_t v = 0; v < w.points.size(); ++v) joined += used[v] && sets.find(v) != v;
  if (joined > 0)
    for (Tri& t : w.triangles)
      for (std::size_t& v : t) v = sets.find(v);
  return joined;
}

std::size_t dropRepeatedVertices(Work& w) {
  std::vector<bool> keep(w.triangles.size());
  std::size_t dropped = 0;
  for (std::size_t t = 0; t < w.triangles.size(); ++t) {
    const Tri& v = w.triangles[t];
    keep[t] = v[0] != v[1] && v[1] != v[2] && v[2] != v[0];
    dropped += !keep[t];
  }
  if (dropped > 0) w.keepTriangles(keep);
  return dropped;
}

/// Removes the triangles whose height over their longest edge is at most `tolerance` (a vertex
/// on the opposite edge): the neighbour across that edge is split at the vertex, so that no crack
/// is left. Returns how many were removed.
std::size_t removeZeroArea(Work& w, double tolerance) {
  struct Flat {
    std::size_t triangle;
    int corner;  // the vertex on the longest edge, which runs from corner + 1 to corner + 2
  };
  std::vector<Flat> flats;
  for (std::size_t t = 0; t < w.triangles.size(); ++t) {
    const Tri& v = w.triangles[t];
    int corner = 0;
    double longest = -1;
    for (int k = 0; k < 3; ++k) {
      const double length = norm(sub(w.points[v[(k + 2) % 3]], w.points[v[(k + 1) % 3]]));
      if (length > longest) {
        longest = length;
        corner = k;
      }
    }
    const double twice_area =
        norm(cross(sub(w.points[v[1]], w.points[v[0]]), sub(w.points[v[2]], w.points[v[0]])));
    if (twice_area <= tolerance * longest) flats.push_back({t, corner});
  }
  if (flats.empty()) return 0;
  // Triangles by undirected edge, kept up to date as neighbours are split.
  auto key = [](std::size_t a, std::size_t b) {
    return std::make_pair(std::min(a, b), std::max(a, b));
  };
  struct PairHash {
    std::size_t operator()(const std::pair<std::size_t, std::size_t>& p) const {
      return std::hash<std::size_t>()(p.first * 0x9E3779B97F4A7C15ULL ^ p.second);
    }
  };
  std::unordered_map<std::pair<std::size_t, std::size_t>, std::vector<std::size_t>, PairHash>
      by_edge;
  auto link = [&](std::size_t t, bool add) {
    const Tri& v = w.triangles[t];
    for (int k = 0; k < 3; ++k) {
      auto& list = by_edge[key(v[k], v[(k + 1) % 3])];
      if (add) {
        list.push_back(t);
      } else {
        list.erase(std::remove(list.begin(), list.end(), t), list.end());
      }
    }
  };
  for (std::size_t t = 0; t < w.triangles.size(); ++t) link(t, true);
  std::vector<bool> keep(w.triangles.size(), true), is_flat(w.triangles.size(), false);
  for (const Flat& f : flats) is_flat[f.triangle] = true;
  for (const Flat& flat : flats) {
    const Tri v = w.triangles[flat.triangle];
    const std::size_t c = v[flat.corner], a = v[(flat.corner + 1) % 3],
                      b = v[(flat.corner + 2) % 3];
    link(flat.triangle, false);
    keep[flat.triangle] = false;
    // Split a neighbour that is not flat itself (whose corner would then be stale); none: the
    // edge is on the boundary and dropping the triangle leaves no crack.
    const auto& across = by_edge[key(a, b)];
    const auto it =
        std::find_if(across.begin(), across.end(), [&](std::size_t u) { return !is_flat[u]; });
    if (it == across.end()) continue;
    const std::size_t u = *it;
    link(u, false);
    Tri& n = w.triangles[u];
    int k = 0;
    while (!((n[k] == a && n[(k + 1) % 3] == b) || (n[k] == b && n[(k + 1) % 3] == a))) ++k;
    const std::size_t p = n[k], q = n[(k + 1) % 3], d = n[(k + 2) % 3];
    n = {p, c, d};
    w.triangles.push_back({c, q, d});
    w.origin.push_back(w.origin[u]);
    keep.push_back(true);
    is_flat.push_back(false);
    link(u, true);
    link(w.triangles.size() - 1, true);
  }
  w.keepTriangles(keep);
  return flats.size();
}

std::size_t dropDuplicates(Work& w) {
  std::vector<std::pair<Tri, std::size_t>> sorted(w.triangles.size());
  for (std::size_t t = 0; t < w.triangles.size(); ++t) {
    Tri v = w.triangles[t];
    std::sort(v.begin(), v.end());
    sorted[t] = {v, t};
  }
  std::sort(sorted.begin(), sorted.end());
  std::vector<bool> keep(w.triangles.size(), true);
  std::size_t dropped = 0;
  for (std::size_t i = 1; i < sorted.size(); ++i)
    if (sorted[i].first == sorted[i - 1].first) {
      keep[sorted[i].second] = false;
      ++dropped;
    }
  if (dropped > 0) w.keepTriangles(keep);
  return dropped;
}

/// Pieces that share no vertex: the piece (its lowest vertex) of each triangle.
std::vector<std::size_t> pieces(const Work& w) {
  UnionFind sets(w.points.size());
  for (const Tri& t : w.triangles) {
    sets.join(t[0], t[1]);
    sets.join(t[1], t[2]);
  }
  std::vector<std::size_t> piece(w.triangles.size());
  for (std::size_t t = 0; t < w.triangles.size(); ++t) piece[t] = sets.find(w.triangles[t][0]);
  return piece;
}

/// Drops the pieces with fewer than `fraction` of the triangles, except the largest.
/// Returns {pieces dropped, triangles dropped}.
std::pair<std::size_t, std::size_t> dropFragments(Work& w, double fraction) {
  const std::vector<std::size_t> piece = pieces(w);
  std::unordered_map<std::size_t, std::size_t> size;
  for (std::size_t p : piece) ++size[p];
  std::size_t largest = 0;
  for (const auto& [p, n] : size) largest = std::max(largest, n);
  const double minimum =
      std::min(fraction * static_cast<double>(w.triangles.size()), static_cast<double>(largest));
  std::size_t dropped_pieces = 0, dropped_triangles = 0;
  for (const auto& [p, n] : size)
    if (static_cast<double>(n) < minimum) {
      ++dropped_pieces;
      dropped_triangles += n;
    }
  if (dropped_pieces > 0) {
    std::vector<bool> keep(w.triangles.size());
    for (std::size_t t = 0; t < w.triangles.size(); ++t)
      keep[t] = static_cast<double>(size[piece[t]]) >= minimum;
    w.keepTriangles(keep);
  }
  return {dropped_pieces, dropped_triangles};
}

Vec3 midpoint(const Work& w, std::size_t a, std::size_t b) {
  return lerp(w.points[a], w.points[b], 0.5);
}

/// Drops fins: triangles on an edge of more than two triangles whose other two edges belong to
/// no other triangle (a flap a segmentation left on a surface). Returns how many.
std::size_t dropFins(Work& w) {
  const std::vector<EdgeUse> uses = edgeUses(w.triangles);
  std::vector<int> free_edges(w.triangles.size(), 0);
  std::vector<bool> on_crowded(w.triangles.size(), false);
  forEachEdge(uses, [&](std::size_t i, std::size_t j) {
    for (std::size_t u = i; u < j; ++u) {
      if (j - i == 1) ++free_edges[uses[u].triangle];
      if (j - i > 2) on_crowded[uses[u].triangle] = true;
    }
  });
  std::vector<bool> keep(w.triangles.size(), true);
  std::size_t dropped = 0;
  for (std::size_t t = 0; t < w.triangles.size(); ++t)
    if (on_crowded[t] && free_edges[t] == 2) {
      keep[t] = false;
      ++dropped;
    }
  if (dropped > 0) w.keepTriangles(keep);
  return dropped;
}

/// What splitNonManifold() did.
struct Split {
  std::size_t edges = 0;      // edges of more than two triangles, paired into sheets
  std::size_t triangles = 0;  // the triangles on them
  std::size_t vertices = 0;   // vertices given copies (at those edges, or bow-ties)
  std::size_t copies = 0;     // copies made
};

/// Makes the surface manifold as segmentations leave it where two parts of a body touch along
/// an edge or at a vertex (voxels touching diagonally):
/// 1. Around each edge of more than two triangles, the triangles are sorted by angle about the
///    edge and paired with an angular neighbour; of the ways to pair them, the one whose pairs
///    run through the edge in opposite directions and enclose the material between them (each
///    normal pointing away from its partner: the touching parts come apart rather than fused)
///    is taken. Of an odd number, one triangle is left unpaired (its edge becomes a boundary).
/// 2. At each vertex, the triangles around it that are joined through edges at the vertex make
///    its fans; each fan but the first gets a copy of the vertex, and each copy moves a tenth of
///    the fan's mean edge towards the fan's centre so that the sheets no longer touch (a mesher
///    needs them apart).
Split splitNonManifold(Work& w) {
  Split split;
  const std::size_t n = w.triangles.size();
  const std::vector<EdgeUse> uses = edgeUses(w.triangles);
  // across[t][k]: the triangle across edge k (vertices k, k + 1) of t, kNone on the boundary.
  std::vector<std::array<std::size_t, 3>> across(n, {kNone, kNone, kNone});
  auto link = [&](std::size_t s, std::size_t t, std::size_t lo, std::size_t hi) {
    for (std::size_t x : {s, t}) {
      const std::size_t y = x == s ? t : s;
      for (int k = 0; k < 3; ++k) {
        const std::size_t a = w.triangles[x][k], b = w.triangles[x][(k + 1) % 3];
        if (std::min(a, b) == lo && std::max(a, b) == hi) across[x][k] = y;
      }
    }
  };
  auto normal = [&](std::size_t t) {
    const Tri& v = w.triangles[t];
    return cross(sub(w.points[v[1]], w.points[v[0]]), sub(w.points[v[2]], w.points[v[0]]));
  };
  forEachEdge(uses, [&](std::size_t i, std::size_t j) {
    if (j - i == 2) link(uses[i].triangle, uses[i + 1].triangle, uses[i].lo, uses[i].hi);
    if (j - i <= 2) return;
    ++split.edges;
    split.triangles += j - i;
    const std::size_t lo = uses[i].lo, hi = uses[i].hi;
    const Vec3 axis = sub(w.points[hi], w.points[lo]);
    // Each triangle's direction away from the edge, perpendicular to it, and its angle.
    struct Wing {
      std::size_t use;
      Vec3 out;
      double angle;
    };
    std::vector<Wing> wings;
    const double axis2 = dot(axis, axis);
    for (std::size_t u = i; u < j; ++u) {
      const Tri& v = w.triangles[uses[u].triangle];
      std::size_t c = v[0];
      for (std::size_t x : v)
        if (x != lo && x != hi) c = x;
      Vec3 r = sub(w.points[c], w.points[lo]);
      const double along = axis2 > 0 ? dot(r, axis) / axis2 : 0;
      for (int k = 0; k < 3; ++k) r[k] -= along * axis[k];
      wings.push_back({u, r, 0});
    }
    const Vec3& ref = wings[0].out;
    const Vec3 side = cross(axis, ref);
    for (Wing& wing : wings) wing.angle = std::atan2(dot(side, wing.out), dot(ref, wing.out));
    std::sort(wings.begin(), wings.end(),
              [](const Wing& a, const Wing& b) { return a.angle < b.angle; });
    const std::size_t k = wings.size();
    // A pair (a, b) of angular neighbours: 2 when opposite in direction and enclosing material,
    // 1 when only opposite, 0 otherwise.
    auto score = [&](std::size_t a, std::size_t b) {
      const EdgeUse& ua = uses[wings[a].use];
      const EdgeUse& ub = uses[wings[b].use];
      if (ua.forward == ub.forward) return 0;
      Vec3 mid;
      for (int c = 0; c < 3; ++c) {
        const double la = norm(wings[a].out), lb = norm(wings[b].out);
        mid[c] = (la > 0 ? wings[a].out[c] / la : 0) + (lb > 0 ? wings[b].out[c] / lb : 0);
      }
      // b follows a by less than half a turn unless they are the last and the first.
      double span = wings[b].angle - wings[a].angle;
      if (span < 0) span += 2 * std::numbers::pi;
      if (span > std::numbers::pi)
        for (double& c : mid) c = -c;
      const bool away = dot(normal(ua.triangle), mid) < 0 && dot(normal(ub.triangle), mid) < 0;
      return away ? 2 : 1;
    };
    // Candidate pairings: consecutive pairs starting at `first`, the one left out of an odd
    // count being the one before `first`.
    std::size_t best_first = 0;
    int best = -1;
    for (std::size_t first = 0; first < (k % 2 == 0 ? 2 : k); ++first) {
      int total = 0;
      for (std::size_t p = 0; p + 1 < k; p += 2)
        total += score((first + p) % k, (first + p + 1) % k);
      if (total > best) best = total, best_first = first;
    }
    for (std::size_t p = 0; p + 1 < k; p += 2) {
      const std::size_t a = wings[(best_first + p) % k].use,
                        b = wings[(best_first + p + 1) % k].use;
      link(uses[a].triangle, uses[b].triangle, lo, hi);
    }
  });

  // Fans around each vertex: triangles joined through the edges at the vertex.
  std::vector<std::vector<std::pair<std::size_t, int>>> around(w.points.size());
  for (std::size_t t = 0; t < n; ++t)
    for (int k = 0; k < 3; ++k) around[w.triangles[t][k]].push_back({t, k});
  const std::size_t original_points = w.points.size();
  for (std::size_t v = 0; v < original_points; ++v) {
    const auto& corners = around[v];
    if (corners.size() < 2) continue;
    UnionFind fans(corners.size());
    for (std::size_t a = 0; a < corners.size(); ++a) {
      const auto [t, k] = corners[a];
      // The two edges of t at v: k (v → next) and k + 2 (previous → v).
      for (std::size_t other : {across[t][k], across[t][(k + 2) % 3]})
        for (std::size_t b = 0; b < corners.size(); ++b)
          if (corners[b].first == other) fans.join(a, b);
    }
    std::vector<std::size_t> roots;
    for (std::size_t a = 0; a < corners.size(); ++a)
      if (fans.find(a) == a) roots.push_back(a);
    if (roots.size() < 2) continue;
    ++split.vertices;
    const Vec3 at_v = w.points[v];
    for (std::size_t r = 0; r < roots.size(); ++r) {
      // The fan's centre (its corners' other vertices, averaged) and its mean edge at v.
      Vec3 centre{0, 0, 0};
      double edge = 0;
      std::size_t count = 0;
      for (std::size_t a = 0; a < corners.size(); ++a)
        if (fans.find(a) == roots[r])
          for (std::size_t x : w.triangles[corners[a].first])
            if (x != v) {
              for (int c = 0; c < 3; ++c) centre[c] += w.points[x][c];
              edge += norm(sub(w.points[x], at_v));
              ++count;
            }
      for (double& c : centre) c /= static_cast<double>(count);
      edge /= static_cast<double>(count);
      const Vec3 towards = sub(centre, at_v);
      const double length = norm(towards);
      const Vec3 moved = length > 0 ? lerp(at_v, centre, std::min(1.0, 0.1 * edge / length)) : at_v;
      std::size_t copy = v;
      if (r > 0) {
        copy = w.points.size();
        w.points.push_back(moved);
        ++split.copies;
      } else {
        w.points[v] = moved;
      }
      for (std::size_t a = 0; a < corners.size(); ++a)
        if (fans.find(a) == roots[r]) w.triangles[corners[a].first][corners[a].second] = copy;
    }
  }
  return split;
}

/// Flips triangles so that neighbours run through their shared edge in opposite directions;
/// per piece, the orientation that most of its triangles already have is kept. Returns how many
/// were flipped.
std::size_t orientConsistently(Work& w, const std::vector<EdgeUse>& uses) {
  const std::size_t n = w.triangles.size();
  // The neighbour across each of a triangle's (manifold) edges, kNone on the boundary, and
  // whether the two run through the edge the same way (one must flip relative to the other).
  struct Neighbour {
    std::size_t triangle = kNone;
    bool same = false;
  };
  std::vector<std::array<Neighbour, 3>> next(n);
  std::vector<int> filled(n, 0);
  forEachEdge(uses, [&](std::size_t i, std::size_t j) {
    if (j - i != 2) return;
    const bool same = uses[i].forward == uses[i + 1].forward;
    const std::size_t s = uses[i].triangle, t = uses[i + 1].triangle;
    next[s][filled[s]++] = {t, same};
    next[t][filled[t]++] = {s, same};
  });
  std::vector<int> flip(n, -1);
  std::vector<std::size_t> queue, piece;
  std::size_t flipped = 0;
  for (std::size_t seed = 0; seed < n; ++seed) {
    if (flip[seed] >= 0) continue;
    flip[seed] = 0;
    piece.clear();
    queue.assign(1, seed);
    while (!queue.empty()) {
      const std::size_t t = queue.back();
      queue.pop_back();
      piece.push_back(t);
      for (const auto& [u, same] : next[t]) {
        if (u == kNone) continue;
        const int wanted = flip[t] ^ static_cast<int>(same);
        if (flip[u] < 0) {
          flip[u] = wanted;
          queue.push_back(u);
        } else if (flip[u] != wanted) {
          const Tri& a = w.triangles[t];
          const Tri& b = w.triangles[u];
          std::size_t shared[2], k = 0;
          for (std::size_t x : a)
            if (std::find(b.begin(), b.end(), x) != b.end() && k < 2) shared[k++] = x;
          throw SurfaceDefect(
              "it cannot be oriented consistently (Möbius-like): going around the surface turns " +
              w.name(t) + " over, at " + at(midpoint(w, shared[0], shared[1 % k])));
        }
      }
    }
    std::size_t marked = 0;
    for (std::size_t t : piece) marked += flip[t];
    const bool invert = 2 * marked > piece.size();
    for (std::size_t t : piece) {
      if ((flip[t] == 1) != invert) {
        std::swap(w.triangles[t][1], w.triangles[t][2]);
        ++flipped;
      }
    }
  }
  return flipped;
}

/// The boundary loops, each as its vertices v0, v1, ... such that the triangles run v_i → v_i+1.
std::vector<std::vector<std::size_t>> boundaryLoops(const Work& w,
                                                    const std::vector<EdgeUse>& uses) {
  std::vector<std::size_t> next(w.points.size(), kNone);
  std::vector<std::size_t> starts;
  forEachEdge(uses, [&](std::size_t i, std::size_t j) {
    if (j - i != 1) return;
    const std::size_t from = uses[i].forward ? uses[i].lo : uses[i].hi;
    next[from] = uses[i].forward ? uses[i].hi : uses[i].lo;
    starts.push_back(from);
  });
  std::vector<std::vector<std::size_t>> loops;
  std::vector<bool> seen(w.points.size(), false);
  for (std::size_t s : starts) {
    if (seen[s]) continue;
    std::vector<std::size_t> loop;
    for (std::size_t v = s; !seen[v]; v = next[v]) {
      // Manifold vertices (checked before) have one boundary edge out and one in.
      if (next[v] == kNone) throw std::logic_error("repairSurface: an open boundary chain");
      seen[v] = true;
      loop.push_back(v);
    }
    loops.push_back(std::move(loop));
  }
  return loops;
}

double perimeter(const Work& w, const std::vector<std::size_t>& loop) {
  double length = 0;
  for (std::size_t i = 0; i < loop.size(); ++i)
    length += norm(sub(w.points[loop[(i + 1) % loop.size()]], w.points[loop[i]]));
  return length;
}

Vec3 centroid(const Work& w, const std::vector<std::size_t>& loop) {
  Vec3 c{0, 0, 0};
  for (std::size_t v : loop)
    for (int k = 0; k < 3; ++k) c[k] += w.points[v][k] / static_cast<double>(loop.size());
  return c;
}

/// Closes `loop` with triangles that run through its edges the other way.
void fillLoop(Work& w, const std::vector<std::size_t>& loop) {
  if (loop.size() == 3) {
    w.triangles.push_back({loop[0], loop[2], loop[1]});
    w.origin.push_back(kNone);
    return;
  }
  const std::size_t c = w.points.size();
  w.points.push_back(centroid(w, loop));
  for (std::size_t i = 0; i < loop.size(); ++i) {
    w.triangles.push_back({loop[(i + 1) % loop.size()], loop[i], c});
    w.origin.push_back(kNone);
  }
}

double bboxDiagonal(const Work& w) {
  Vec3 lo = w.points[w.triangles[0][0]], hi = lo;
  for (const Tri& t : w.triangles)
    for (std::size_t v : t)
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], w.points[v][k]);
        hi[k] = std::max(hi[k], w.points[v][k]);
      }
  return norm(sub(hi, lo));
}

double tetVolume(const Vec3& a, const Vec3& b, const Vec3& c) { return dot(a, cross(b, c)) / 6; }

/// Reverses the pieces that enclose a negative volume, the open loops capped by fans around their
/// centroids. Returns {pieces reversed, triangles in them}.
std::pair<std::size_t, std::size_t> turnOutward(Work& w,
                                                const std::vector<std::vector<std::size_t>>& open) {
  const std::vector<std::size_t> piece = pieces(w);
  std::unordered_map<std::size_t, double> volume;
  std::unordered_map<std::size_t, std::size_t> size;
  for (std::size_t t = 0; t < w.triangles.size(); ++t) {
    const Tri& v = w.triangles[t];
    volume[piece[t]] += tetVolume(w.points[v[0]], w.points[v[1]], w.points[v[2]]);
    ++size[piece[t]];
  }
  if (!open.empty()) {
    UnionFind sets(w.points.size());  // the loops' pieces, numbered as pieces() does
    for (const Tri& t : w.triangles) {
      sets.join(t[0], t[1]);
      sets.join(t[1], t[2]);
    }
    for (const auto& loop : open) {
      const Vec3 c = centroid(w, loop);
      double& v = volume[sets.find(loop[0])];
      for (std::size_t i = 0; i < loop.size(); ++i)
        v += tetVolume(w.points[loop[(i + 1) % loop.size()]], w.points[loop[i]], c);
    }
  }
  std::size_t reversed = 0, triangles = 0;
  for (const auto& [p, v] : volume)
    if (v < 0) {
      ++reversed;
      triangles += size[p];
    }
  if (reversed > 0)
    for (std::size_t t = 0; t < w.triangles.size(); ++t)
      if (volume[piece[t]] < 0) std::swap(w.triangles[t][1], w.triangles[t][2]);
  return {reversed, triangles};
}

/// Whether segment pq crosses triangle abc (strictly: touching does not count); `where` is the
/// crossing point.
bool segmentCrosses(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c,
                    Vec3& where) {
  const double dp = orient(a, b, c, p), dq = orient(a, b, c, q);
  if (!((dp > 0 && dq < 0) || (dp < 0 && dq > 0))) return false;
  const double s1 = orient(p, q, a, b), s2 = orient(p, q, b, c), s3 = orient(p, q, c, a);
  if (!((s1 > 0 && s2 > 0 && s3 > 0) || (s1 < 0 && s2 < 0 && s3 < 0))) return false;
  where = lerp(p, q, dp / (dp - dq));
  return true;
}

/// Whether triangles s and t (not sharing an edge) cross. Sharing a vertex, they cross only if an
/// edge opposite the shared vertex crosses the other triangle (coplanar overlaps not tested).
bool trianglesCross(const Work& w, const Tri& s, const Tri& t, Vec3& where) {
  int shared_s = -1, shared_t = -1;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (s[i] == t[j]) {
        shared_s = i;
        shared_t = j;
      }
  const auto& P = w.points;
  for (int pass = 0; pass < 2; ++pass) {
    const Tri& e = pass == 0 ? s : t;  // edges of e against triangle f
    const Tri& f = pass == 0 ? t : s;
    const int skip = pass == 0 ? shared_s : shared_t;
    for (int k = 0; k < 3; ++k) {
      if (skip >= 0 && (k == skip || (k + 1) % 3 == skip)) continue;  // an edge from the shared
      if (segmentCrosses(P[e[k]], P[e[(k + 1) % 3]], P[f[0]], P[f[1]], P[f[2]], where)) return true;
    }
  }
  return false;
}

void rejectSelfIntersections(const Work& w) {
  const std::size_t n = w.triangles.size();
  std::vector<Vec3> lo(n), hi(n);
  Vec3 all_lo = w.points[w.triangles[0][0]], all_hi = all_lo;
  double mean_extent = 0;
  for (std::size_t t = 0; t < n; ++t) {
    lo[t] = hi[t] = w.points[w.triangles[t][0]];
    for (std::size_t v : w.triangles[t])
      for (int k = 0; k < 3; ++k) {
        lo[t][k] = std::min(lo[t][k], w.points[v][k]);
        hi[t][k] = std::max(hi[t][k], w.points[v][k]);
      }
    double extent = 0;
    for (int k = 0; k < 3; ++k) {
      extent = std::max(extent, hi[t][k] - lo[t][k]);
      all_lo[k] = std::min(all_lo[k], lo[t][k]);
      all_hi[k] = std::max(all_hi[k], hi[t][k]);
    }
    mean_extent += extent / static_cast<double>(n);
  }
  // A uniform grid of cells about a triangle's size, no more cells than a few per triangle.
  double cell = std::max(mean_extent, 1e-12 * norm(sub(all_hi, all_lo)));
  if (!(cell > 0)) return;  // every point at one place: no triangle of non-zero area is left
  std::uint64_t dims[3];
  for (;;) {
    double total = 1;
    for (int k = 0; k < 3; ++k) {
      dims[k] = static_cast<std::uint64_t>((all_hi[k] - all_lo[k]) / cell) + 1;
      total *= static_cast<double>(dims[k]);
    }
    if (total <= 8.0 * static_cast<double>(n) + 1000) break;
    cell *= 1.5;
  }
  auto cellOf = [&](const Vec3& p, int k) {
    return std::min(dims[k] - 1, static_cast<std::uint64_t>((p[k] - all_lo[k]) / cell));
  };
  auto cellIndex = [&](const Vec3& p) {
    return (cellOf(p, 0) * dims[1] + cellOf(p, 1)) * dims[2] + cellOf(p, 2);
  };
  std::size_t crossings = 0;
  std::pair<std::size_t, std::size_t> first{kNone, kNone};
  Vec3 first_at = Vec3::Zero();
  auto overlap = [&](std::size_t s, std::size_t t) {
    for (int k = 0; k < 3; ++k)
      if (lo[s][k] > hi[t][k] || lo[t][k] > hi[s][k]) return false;
    return true;
  };
  auto test = [&](std::size_t s, std::size_t t) {
    int shared = 0;
    for (std::size_t u : w.triangles[s])
      for (std::size_t v : w.triangles[t]) shared += u == v;
    Vec3 where;
    if (shared >= 2 || !trianglesCross(w, w.triangles[s], w.triangles[t], where)) return;
    ++crossings;
    const std::pair<std::size_t, std::size_t> pair{std::min(s, t), std::max(s, t)};
    if (first.first == kNone || pair < first) {
      first = pair;
      first_at = where;
    }
  };
  // Triangles much larger than the cells (a CAD-like mesh's big flat faces) are tested against
  // all others instead of filling many cells.
  constexpr std::uint64_t kMaxCells = 64;
  std::vector<bool> large(n, false);
  std::vector<std::pair<std::uint64_t, std::size_t>> entries;  // (cell, triangle)
  for (std::size_t t = 0; t < n; ++t) {
    std::uint64_t covered = 1;
    for (int k = 0; k < 3; ++k) covered *= cellOf(hi[t], k) - cellOf(lo[t], k) + 1;
    if (covered > kMaxCells) {
      large[t] = true;
      continue;
    }
    for (std::uint64_t i = cellOf(lo[t], 0); i <= cellOf(hi[t], 0); ++i)
      for (std::uint64_t j = cellOf(lo[t], 1); j <= cellOf(hi[t], 1); ++j)
        for (std::uint64_t k = cellOf(lo[t], 2); k <= cellOf(hi[t], 2); ++k)
          entries.push_back({(i * dims[1] + j) * dims[2] + k, t});
  }
  std::sort(entries.begin(), entries.end());
  for (std::size_t a = 0; a < entries.size();) {
    std::size_t b = a + 1;
    while (b < entries.size() && entries[b].first == entries[a].first) ++b;
    for (std::size_t i = a; i < b; ++i)
      for (std::size_t j = i + 1; j < b; ++j) {
        const std::size_t s = entries[i].second, t = entries[j].second;
        if (!overlap(s, t)) continue;
        // Each pair once: in the cell of the low corner of the boxes' overlap.
        Vec3 overlap_lo;
        for (int k = 0; k < 3; ++k) overlap_lo[k] = std::max(lo[s][k], lo[t][k]);
        if (cellIndex(overlap_lo) == entries[a].first) test(s, t);
      }
    a = b;
  }
  for (std::size_t s = 0; s < n; ++s)
    if (large[s])
      for (std::size_t t = 0; t < n; ++t)
        if (t != s && (!large[t] || t > s) && overlap(s, t)) test(s, t);
  if (crossings > 0)
    throw SurfaceDefect("it intersects itself: " + counted(crossings, "pair", "pairs") +
                        " of triangles cross; " + w.name(first.first) + " and " +
                        w.name(first.second) + " cross at " + at(first_at));
}

/// Drops the points no triangle uses, keeping the others' order.
void dropUnusedPoints(Work& w) {
  std::vector<std::size_t> index(w.points.size(), kNone);
  for (const Tri& t : w.triangles)
    for (std::size_t v : t) index[v] = 0;
  std::size_t n = 0;
  for (std::size_t v = 0; v < w.points.size(); ++v)
    if (index[v] != kNone) {
      index[v] = n;
      w.points[n++] = w.points[v];
    }
  w.points.resize(n);
  for (Tri& t : w.triangles)
    for (std::size_t& v : t) v = index[v];
}

}  // namespace

RepairedSurface repairSurface(const SurfaceMesh& in, SurfaceKind kind,
                              const RepairOptions& options) {
  checkInput(in);
  RepairedSurface result;
  auto& repairs = result.repairs;
  Work w{in.points, in.triangles, std::vector<std::size_t>(in.triangles.size())};
  std::iota(w.origin.begin(), w.origin.end(), 0);
  auto nothingLeft = [&] {
    if (w.triangles.empty()) throw SurfaceDefect("no triangle left");
  };
  nothingLeft();

  {
    std::vector<bool> used(in.points.size(), false);
    for (const Tri& t : in.triangles)
      for (std::size_t v : t) used[v] = true;
    const auto unused = static_cast<std::size_t>(std::count(used.begin(), used.end(), false));
    if (unused > 0)
      repairs.push_back("dropped " + counted(unused, "unused vertex", "unused vertices"));
  }
  if (std::size_t n = weld(w, options.weld_tolerance); n > 0)
    repairs.push_back("welded " + counted(n, "duplicate vertex", "duplicate vertices"));
  if (std::size_t n = dropRepeatedVertices(w); n > 0)
    repairs.push_back("dropped " + counted(n, "triangle", "triangles") + " with a repeated vertex");
  nothingLeft();
  if (std::size_t n = removeZeroArea(w, options.weld_tolerance); n > 0)
    repairs.push_back("removed " + counted(n, "zero-area triangle", "zero-area triangles") +
                      " (the neighbour across the long edge split at the middle vertex)");
  nothingLeft();
  if (std::size_t n = dropDuplicates(w); n > 0)
    repairs.push_back("dropped " + counted(n, "duplicate triangle", "duplicate triangles"));
  // The result: the input itself when clean (exactly as given), else the repaired work copy.
  auto takeResult = [&] {
    dropUnusedPoints(w);
    if (repairs.empty()) {
      result.surface = in;
    } else {
      result.surface.points = std::move(w.points);
      result.surface.triangles = std::move(w.triangles);
    }
  };
  if (kind == SurfaceKind::kGeometryOnly) {  // pieces may overlap, touch, be open: as given
    takeResult();
    return result;
  }
  if (std::size_t n = dropFins(w); n > 0)
    repairs.push_back("dropped " + counted(n, "fin triangle", "fin triangles") +
                      " (on an edge of more than two triangles, free on their other edges)");
  if (const Split split = splitNonManifold(w); split.vertices > 0) {
    std::string text = "split ";
    if (split.edges > 0)
      text += counted(split.edges, "non-manifold edge", "non-manifold edges") + " (" +
              counted(split.triangles, "triangle", "triangles") + " on them) into sheets, and ";
    text += counted(split.vertices, "vertex", "vertices") + " where separate fans met into " +
            count(split.vertices + split.copies) + " (each moved a tenth of an edge into its fan)";
    repairs.push_back(text);
  }
  if (auto [pieces_dropped, triangles] = dropFragments(w, options.max_fragment_fraction);
      pieces_dropped > 0)
    repairs.push_back("dropped " +
                      counted(pieces_dropped, "disconnected fragment", "disconnected fragments") +
                      " of " + counted(triangles, "triangle", "triangles"));

  std::vector<EdgeUse> uses = edgeUses(w.triangles);
  if (std::size_t n = orientConsistently(w, uses); n > 0) {
    repairs.push_back("flipped " + counted(n, "triangle", "triangles") +
                      " to make the orientation consistent");
    uses = edgeUses(w.triangles);
  }

  // Holes: small loops filled; large ones are defects, or a skin's cut planes left open.
  const double limit = options.max_hole_fraction * bboxDiagonal(w);
  std::vector<std::vector<std::size_t>> open;
  std::vector<std::size_t> filled;
  std::size_t too_large = 0, largest = kNone;
  double largest_perimeter = 0;
  const std::vector<std::vector<std::size_t>> loops = boundaryLoops(w, uses);
  for (std::size_t i = 0; i < loops.size(); ++i) {
    const double length = perimeter(w, loops[i]);
    if (length < limit) {
      fillLoop(w, loops[i]);
      filled.push_back(loops[i].size());
    } else if (kind == SurfaceKind::kOpenSkin) {
      open.push_back(loops[i]);
    } else if (++too_large, length > largest_perimeter) {
      largest_perimeter = length;
      largest = i;
    }
  }
  if (too_large > 0) {
    const auto& loop = loops[largest];
    const std::string hole =
        "of " + count(loop.size()) + " edges (perimeter " + millimetres(largest_perimeter) + ")";
    const std::string rule = "; holes are filled below " + millimetres(limit) +
                             " (max_hole_fraction of the bounding-box diagonal)";
    throw SurfaceDefect(too_large == 1
                            ? "a hole " + hole + " is too large to fill, at " +
                                  at(w.points[loop[0]]) + rule
                            : count(too_large) + " holes are too large to fill; the largest, " +
                                  hole + ", passes through " + at(w.points[loop[0]]) + rule);
  }
  if (!filled.empty())
    repairs.push_back("filled " + counted(filled.size(), "hole", "holes") + " of " +
                      sizeList(filled) + " edges");
  if (auto [reversed, triangles] = turnOutward(w, open); reversed > 0)
    repairs.push_back("turned " + counted(reversed, "inside-out piece", "inside-out pieces") +
                      " (" + counted(triangles, "triangle", "triangles") + ") outward");

  rejectSelfIntersections(w);
  takeResult();
  if (kind == SurfaceKind::kOpenSkin) {
    result.boundary_loops = open.size();
  } else {
    result.enclosed_volume = enclosedVolume(result.surface);
  }
  return result;
}

}  // namespace haystack::tools::mesh
