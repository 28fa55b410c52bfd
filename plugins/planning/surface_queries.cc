#include "plugins/planning/surface_queries.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

#include "components/controller/obstacle_geometry.h"

namespace haystack::planning {

namespace {

constexpr std::uint32_t kLeafSize = 4;
// A tree of up to 2^kMaxDepth leaves; the median split keeps it about log2(n / 4) deep.
constexpr std::size_t kStackSize = 128;

using components::closestPointOnTriangle;
using components::closestSegmentTriangle;
using components::kTouchTolerance;

/// A fixed stack for the traversals (no allocation per query).
template <typename T>
class Stack {
 public:
  void push(const T& v) { data_[size_++] = v; }
  T pop() { return data_[--size_]; }
  bool empty() const { return size_ == 0; }

 private:
  std::array<T, kStackSize> data_;
  std::size_t size_ = 0;
};

Vec3 closestOnSegment(const Vec3& x, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double l2 = d.squaredNorm();
  if (l2 == 0) return a;
  return a + std::clamp((x - a).dot(d) / l2, 0.0, 1.0) * d;
}

/// closestPointOnTriangle, also for a triangle of zero area (the union of its edges), where
/// Ericson's interior formula divides by zero.
Vec3 closestOnTriangle(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c,
                       bool degenerate) {
  if (!degenerate) return closestPointOnTriangle(x, a, b, c);
  Vec3 best = closestOnSegment(x, a, b);
  for (const Vec3& y : {closestOnSegment(x, b, c), closestOnSegment(x, c, a)})
    if ((y - x).squaredNorm() < (best - x).squaredNorm()) best = y;
  return best;
}

/// The part [t_enter, ...] of the segment a + t d, t in [0, t_max], inside the box grown by
/// margin on every side; false when it misses it.
bool slabEnter(const Vec3& a, const Vec3& d, double t_max, const Eigen::AlignedBox3d& box,
               double margin, double& t_enter) {
  double t0 = 0, t1 = t_max;
  for (int k = 0; k < 3; ++k) {
    const double lo = box.min()[k] - margin, hi = box.max()[k] + margin;
    if (std::abs(d[k]) < 1e-300) {
      if (a[k] < lo || a[k] > hi) return false;
      continue;
    }
    const double inv = 1.0 / d[k];
    double ta = (lo - a[k]) * inv, tb = (hi - a[k]) * inv;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  t_enter = t0;
  return true;
}

double solidAngle(const Vec3& pa, const Vec3& pb, const Vec3& pc) {
  // Van Oosterom & Strackee (1983): tan(Ω/2) = a·(b×c) / (|a||b||c| + (a·b)|c| + ...).
  const double la = pa.norm(), lb = pb.norm(), lc = pc.norm();
  const double numerator = pa.dot(pb.cross(pc));
  const double denominator = la * lb * lc + pa.dot(pb) * lc + pb.dot(pc) * la + pc.dot(pa) * lb;
  return 2 * std::atan2(numerator, denominator);
}

}  // namespace

double segmentBoxSquaredDistance(const Vec3& a, const Vec3& b, const Eigen::AlignedBox3d& box) {
  // |p(s) - clamp(p(s))|² is a convex quadratic between the parameters where p(s) crosses a
  // slab's plane (at most 6): minimise it on each piece.
  const Vec3 d = b - a;
  std::array<double, 8> breaks{};
  std::size_t n = 0;
  breaks[n++] = 0;
  breaks[n++] = 1;
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0) continue;
    for (double bound : {box.min()[k], box.max()[k]}) {
      const double s = (bound - a[k]) / d[k];
      if (s > 0 && s < 1) breaks[n++] = s;
    }
  }
  // Insertion sort of at most 8 (std::sort here trips GCC 12's -Warray-bounds at -O3).
  for (std::size_t i = 1; i < n; ++i)
    for (std::size_t j = i; j > 0 && breaks[j - 1] > breaks[j]; --j)
      std::swap(breaks[j - 1], breaks[j]);
  double best = kInfinity;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double s0 = breaks[i], s1 = breaks[i + 1];
    const double mid = 0.5 * (s0 + s1);
    double qa = 0, qb = 0, qc = 0;  // qa s² + qb s + qc on this piece
    for (int k = 0; k < 3; ++k) {
      const double x = a[k] + mid * d[k];
      double bound;
      if (x < box.min()[k])
        bound = box.min()[k];
      else if (x > box.max()[k])
        bound = box.max()[k];
      else
        continue;
      const double e = a[k] - bound;
      qa += d[k] * d[k];
      qb += 2 * d[k] * e;
      qc += e * e;
    }
    const double s = qa > 0 ? std::clamp(-qb / (2 * qa), s0, s1) : s0;
    best = std::min(best, std::max(0.0, (qa * s + qb) * s + qc));
    if (best == 0) break;
  }
  return best;
}

double windingNumber(const std::vector<Vec3>& points, const std::vector<Triangle>& triangles,
                     const Vec3& p) {
  double sum = 0;
  for (const Triangle& t : triangles)
    sum += solidAngle(points[t[0]] - p, points[t[1]] - p, points[t[2]] - p);
  return sum / (4 * std::numbers::pi);
}

SurfaceIndex::SurfaceIndex(const TriangleSurface& surface)
    : SurfaceIndex(surface.points, surface.triangles) {}

SurfaceIndex::SurfaceIndex(std::vector<Vec3> points, std::vector<Triangle> triangles)
    : points_(std::move(points)), triangles_(std::move(triangles)) {
  build();
}

Vec3 SurfaceIndex::triangleNormal(Index t) const {
  const Triangle& tri = triangles_[t];
  const Vec3 n = (points_[tri[1]] - points_[tri[0]]).cross(points_[tri[2]] - points_[tri[0]]);
  const double l = n.norm();
  return l > 0 ? Vec3(n / l) : Vec3::Zero();
}

void SurfaceIndex::build() {
  bounds_.setEmpty();
  nodes_.clear();
  order_.resize(triangles_.size());
  std::iota(order_.begin(), order_.end(), Index{0});
  if (triangles_.empty()) return;
  std::vector<Vec3> centroids(triangles_.size());
  for (std::size_t i = 0; i < triangles_.size(); ++i) {
    const Triangle& t = triangles_[i];
    centroids[i] = (points_[t[0]] + points_[t[1]] + points_[t[2]]) / 3;
  }
  nodes_.reserve(2 * (triangles_.size() / kLeafSize + 1));
  buildNode(0, static_cast<std::uint32_t>(triangles_.size()), centroids);
  bounds_ = nodes_.front().box;
}

std::uint32_t SurfaceIndex::buildNode(std::uint32_t begin, std::uint32_t end,
                                      const std::vector<Vec3>& centroids) {
  const auto index = static_cast<std::uint32_t>(nodes_.size());
  nodes_.emplace_back();
  Eigen::AlignedBox3d box, centre_box;
  box.setEmpty();
  centre_box.setEmpty();
  for (std::uint32_t i = begin; i < end; ++i) {
    const Triangle& t = triangles_[order_[i]];
    for (Index v : t) box.extend(points_[v]);
    centre_box.extend(centroids[order_[i]]);
  }
  nodes_[index].box = box;
  int axis = 0;
  const Vec3 extent = centre_box.sizes();
  extent.maxCoeff(&axis);
  if (end - begin <= kLeafSize || !(extent[axis] > 0)) {
    nodes_[index].first = begin;
    nodes_[index].count = end - begin;
    return index;
  }
  const std::uint32_t mid = begin + (end - begin) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                   [&](Index x, Index y) { return centroids[x][axis] < centroids[y][axis]; });
  buildNode(begin, mid, centroids);
  const std::uint32_t right = buildNode(mid, end, centroids);
  nodes_[index].first = right;
  nodes_[index].count = 0;
  return index;
}

SurfaceIndex SurfaceIndex::moved(std::vector<Vec3> points) const {
  if (points.size() != points_.size())
    throw std::invalid_argument("SurfaceIndex::moved: the surface has " +
                                std::to_string(points_.size()) + " points, not " +
                                std::to_string(points.size()));
  SurfaceIndex index;
  index.points_ = std::move(points);
  index.triangles_ = triangles_;
  index.nodes_ = nodes_;
  index.order_ = order_;
  index.bounds_.setEmpty();
  // Children come after their parent: recompute the boxes from the last node back.
  for (std::size_t n = index.nodes_.size(); n-- > 0;) {
    Node& node = index.nodes_[n];
    node.box.setEmpty();
    if (node.count > 0) {
      for (std::uint32_t i = node.first; i < node.first + node.count; ++i)
        for (Index v : index.triangles_[index.order_[i]]) node.box.extend(index.points_[v]);
    } else {
      node.box.extend(index.nodes_[n + 1].box).extend(index.nodes_[node.first].box);
    }
  }
  if (!index.nodes_.empty()) index.bounds_ = index.nodes_.front().box;
  return index;
}

SurfacePoint SurfaceIndex::closestPoint(const Vec3& x, double max_distance) const {
  SurfacePoint best;
  if (nodes_.empty()) return best;
  double best2 = max_distance < kInfinity ? max_distance * max_distance : kInfinity;
  bool found = false;
  Stack<std::uint32_t> stack;
  if (nodes_[0].box.squaredExteriorDistance(x) <= best2) stack.push(0);
  while (!stack.empty()) {
    const std::uint32_t n = stack.pop();
    const Node& node = nodes_[n];
    if (node.box.squaredExteriorDistance(x) > best2) continue;
    if (node.count > 0) {
      for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
        const Index ti = order_[i];
        const Triangle& t = triangles_[ti];
        const Vec3 &a = points_[t[0]], &b = points_[t[1]], &c = points_[t[2]];
        const bool degenerate = (b - a).cross(c - a).squaredNorm() == 0;
        const Vec3 y = closestOnTriangle(x, a, b, c, degenerate);
        const double d2 = (y - x).squaredNorm();
        if (d2 < best2 || (!found && d2 <= best2)) {
          best2 = d2;
          found = true;
          best.point = y;
          best.triangle = ti;
        }
      }
      continue;
    }
    const std::uint32_t left = n + 1, right = node.first;
    const double dl = nodes_[left].box.squaredExteriorDistance(x);
    const double dr = nodes_[right].box.squaredExteriorDistance(x);
    // The nearer child is popped first.
    if (dl <= dr) {
      if (dr <= best2) stack.push(right);
      if (dl <= best2) stack.push(left);
    } else {
      if (dl <= best2) stack.push(left);
      if (dr <= best2) stack.push(right);
    }
  }
  if (found) {
    best.distance = std::sqrt(best2);
    best.normal = triangleNormal(best.triangle);
  }
  return best;
}

SegmentSurfaceDistance SurfaceIndex::segmentDistance(const Vec3& a, const Vec3& b,
                                                     double max_distance) const {
  SegmentSurfaceDistance best;
  if (nodes_.empty()) return best;
  double bound = max_distance;  // the best distance so far, or the caller's bound
  bool found = false;
  struct Entry {
    std::uint32_t node;
    double lower2;  // a lower bound of the squared distance to anything in the node
  };
  Stack<Entry> stack;
  auto bound2 = [&] { return bound < kInfinity ? bound * bound : kInfinity; };
  const double root2 = segmentBoxSquaredDistance(a, b, nodes_[0].box);
  if (root2 <= bound2()) stack.push({0, root2});
  while (!stack.empty()) {
    const Entry e = stack.pop();
    if (e.lower2 > bound2()) continue;
    const Node& node = nodes_[e.node];
    if (node.count > 0) {
      for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
        const Index ti = order_[i];
        const Triangle& t = triangles_[ti];
        const auto c = closestSegmentTriangle(a, b, points_[t[0]], points_[t[1]], points_[t[2]]);
        if (c.distance < bound || (!found && c.distance <= bound)) {
          bound = c.distance;
          found = true;
          best.distance = c.distance;
          best.on_segment = c.on_segment;
          best.on_surface = c.on_triangle;
          best.segment_parameter = c.segment_parameter;
          best.triangle = ti;
        }
      }
      if (found && bound == 0) break;
      continue;
    }
    const std::uint32_t left = e.node + 1, right = node.first;
    // The slab test on the box grown by the bound rejects most boxes before the exact distance
    // (it is a lower bound: the L∞ distance).
    auto lower2 = [&](std::uint32_t child) {
      double t = 0;
      if (bound < kInfinity && !slabEnter(a, b - a, 1.0, nodes_[child].box, bound, t))
        return kInfinity;
      return segmentBoxSquaredDistance(a, b, nodes_[child].box);
    };
    const double dl = lower2(left);
    const double dr = lower2(right);
    const double limit = bound2();
    if (dl <= dr) {
      if (dr <= limit) stack.push({right, dr});
      if (dl <= limit) stack.push({left, dl});
    } else {
      if (dl <= limit) stack.push({left, dl});
      if (dr <= limit) stack.push({right, dr});
    }
  }
  return best;
}

SegmentSurfaceDistance SurfaceIndex::polylineDistance(const std::vector<Vec3>& polyline,
                                                      double max_distance) const {
  SegmentSurfaceDistance best;
  if (polyline.empty()) return best;
  if (polyline.size() == 1) {
    const SurfacePoint p = closestPoint(polyline[0], max_distance);
    if (p.found()) {
      best.distance = p.distance;
      best.on_segment = polyline[0];
      best.on_surface = p.point;
      best.triangle = p.triangle;
    }
    return best;
  }
  double bound = max_distance;
  for (std::size_t i = 0; i + 1 < polyline.size(); ++i) {
    SegmentSurfaceDistance d = segmentDistance(polyline[i], polyline[i + 1], bound);
    if (d.found() && (!best.found() || d.distance < best.distance)) {
      d.segment = i;
      best = d;
      bound = d.distance;
      if (bound == 0) break;
    }
  }
  return best;
}

bool SurfaceIndex::segmentMeets(const Vec3& a, const Vec3& b, double margin) const {
  if (nodes_.empty()) return false;
  const Vec3 d = b - a;
  const double reach = margin + kTouchTolerance;
  Stack<std::uint32_t> stack;
  stack.push(0);
  double t_enter = 0;
  while (!stack.empty()) {
    const std::uint32_t n = stack.pop();
    const Node& node = nodes_[n];
    if (!slabEnter(a, d, 1.0, node.box, reach, t_enter)) continue;
    if (node.count > 0) {
      for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
        const Triangle& t = triangles_[order_[i]];
        if (closestSegmentTriangle(a, b, points_[t[0]], points_[t[1]], points_[t[2]]).distance <=
            reach)
          return true;
      }
      continue;
    }
    stack.push(node.first);
    stack.push(n + 1);
  }
  return false;
}

SegmentContact SurfaceIndex::firstContact(const Vec3& a, const Vec3& b, double margin) const {
  SegmentContact best;
  if (nodes_.empty()) return best;
  const Vec3 d = b - a;
  const double reach = margin + kTouchTolerance;
  struct Entry {
    std::uint32_t node;
    double enter;  // the segment parameter where it enters the node's grown box
  };
  Stack<Entry> stack;
  double t = 0;
  if (slabEnter(a, d, 1.0, nodes_[0].box, reach, t)) stack.push({0, t});
  while (!stack.empty()) {
    const Entry e = stack.pop();
    if (best.found && e.enter > best.segment_parameter) continue;
    const Node& node = nodes_[e.node];
    if (node.count > 0) {
      for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
        const Index ti = order_[i];
        const Triangle& tri = triangles_[ti];
        const auto c =
            closestSegmentTriangle(a, b, points_[tri[0]], points_[tri[1]], points_[tri[2]]);
        if (c.distance > reach) continue;
        if (!best.found || c.segment_parameter < best.segment_parameter) {
          best.found = true;
          best.segment_parameter = c.segment_parameter;
          best.point = c.on_segment;
          best.on_surface = c.on_triangle;
          best.distance = c.distance;
          best.triangle = ti;
        }
      }
      continue;
    }
    const std::uint32_t left = e.node + 1, right = node.first;
    double tl = 0, tr = 0;
    const bool hl = slabEnter(a, d, 1.0, nodes_[left].box, reach, tl);
    const bool hr = slabEnter(a, d, 1.0, nodes_[right].box, reach, tr);
    // The child entered first is popped first.
    if (hl && hr) {
      if (tl <= tr) {
        stack.push({right, tr});
        stack.push({left, tl});
      } else {
        stack.push({left, tl});
        stack.push({right, tr});
      }
    } else if (hl) {
      stack.push({left, tl});
    } else if (hr) {
      stack.push({right, tr});
    }
  }
  return best;
}

double SurfaceIndex::windingNumber(const Vec3& p) const {
  return planning::windingNumber(points_, triangles_, p);
}

bool SurfaceIndex::rayCrossings(const Vec3& p, const Vec3& dir, int& crossings) const {
  constexpr double kEdgeBand = 1e-9;  // barycentric: closer to an edge than this is a graze
  crossings = 0;
  Stack<std::uint32_t> stack;
  stack.push(0);
  const double far = 1e300;
  double t_enter = 0;
  while (!stack.empty()) {
    const std::uint32_t n = stack.pop();
    const Node& node = nodes_[n];
    if (!slabEnter(p, dir, far, node.box, 0, t_enter)) continue;
    if (node.count == 0) {
      stack.push(node.first);
      stack.push(n + 1);
      continue;
    }
    for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
      const Triangle& t = triangles_[order_[i]];
      const Vec3 &a = points_[t[0]], &b = points_[t[1]], &c = points_[t[2]];
      // Möller–Trumbore.
      const Vec3 e1 = b - a, e2 = c - a;
      const Vec3 pv = dir.cross(e2);
      const double det = e1.dot(pv);
      const double scale = e1.norm() * e2.norm();
      if (scale == 0) continue;  // a degenerate triangle has no interior to cross
      const Vec3 tv = p - a;
      if (std::abs(det) <= 1e-12 * scale) {
        // Parallel to the plane: harmless unless the ray runs in it.
        const Vec3 normal = e1.cross(e2);
        if (std::abs(normal.normalized().dot(tv)) <= 1e-12 * std::sqrt(scale)) return false;
        continue;
      }
      const double inv = 1.0 / det;
      const double u = tv.dot(pv) * inv;
      if (u < -kEdgeBand || u > 1 + kEdgeBand) continue;
      const Vec3 qv = tv.cross(e1);
      const double v = dir.dot(qv) * inv;
      if (v < -kEdgeBand || u + v > 1 + kEdgeBand) continue;
      const double dist = e2.dot(qv) * inv;
      if (dist < -1e-12 * std::sqrt(scale)) continue;
      if (dist <= 1e-12 * std::sqrt(scale)) return false;  // p on the surface
      if (u < kEdgeBand || v < kEdgeBand || u + v > 1 - kEdgeBand) return false;
      // det = -dir · (e1 × e2): a crossing along the normal counts +1.
      crossings += det < 0 ? 1 : -1;
    }
  }
  return true;
}

bool SurfaceIndex::contains(const Vec3& p) const {
  if (nodes_.empty() || !bounds_.contains(p)) return false;
  static const std::array<Vec3, 6> kDirections = {
      Vec3(0.5773502691896258, 0.5773502691896258, 0.5773502691896258),
      Vec3(0.2672612419124244, -0.5345224838248488, 0.8017837257372732),
      Vec3(-0.8164965809277261, 0.4082482904638631, 0.4082482904638631),
      Vec3(0.1825741858350554, 0.3651483716701107, -0.9128709291752769),
      Vec3(-0.4558423058385518, -0.5698028822981898, -0.6837634587578276),
      Vec3(0.9534625892455922, 0.1906925178491185, -0.2335296770794011)};
  for (const Vec3& dir : kDirections) {
    int crossings = 0;
    if (rayCrossings(p, dir, crossings)) return crossings != 0;
  }
  return std::abs(windingNumber(p)) > 0.5;
}

}  // namespace haystack::planning
