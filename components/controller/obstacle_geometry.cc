#include "components/controller/obstacle_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace haystack::components {

Vec3 closestPointOnTriangle(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Voronoi regions of the vertices, then of the edges, else the interior.
  const Vec3 ab = b - a, ac = c - a, ap = x - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = x - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Vec3 cp = x - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
    return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denominator = va + vb + vc;
  return a + (vb / denominator) * ab + (vc / denominator) * ac;
}

std::array<double, 2> closestSegmentSegment(const Vec3& p1, const Vec3& q1, const Vec3& p2,
                                            const Vec3& q2) {
  const Vec3 d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  if (a == 0 && e == 0) return {0, 0};
  if (a == 0) return {0, std::clamp(f / e, 0.0, 1.0)};
  const double c = d1.dot(r);
  if (e == 0) return {std::clamp(-c / a, 0.0, 1.0), 0};
  const double b = d1.dot(d2), denominator = a * e - b * b;
  // Parallel segments (denominator 0): any s is as good; take 0 and clamp t.
  double s = denominator > 0 ? std::clamp((b * f - c * e) / denominator, 0.0, 1.0) : 0.0;
  double t = (b * s + f) / e;
  if (t < 0) {
    t = 0;
    s = std::clamp(-c / a, 0.0, 1.0);
  } else if (t > 1) {
    t = 1;
    s = std::clamp((b - c) / a, 0.0, 1.0);
  }
  return {s, t};
}

SegmentTriangleContact closestSegmentTriangle(const Vec3& p, const Vec3& q, const Vec3& a,
                                              const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a);
  const bool flat = n.squaredNorm() == 0;
  if (!flat) {
    // Crossing: the ends on either side of the plane (or on it, not both), and the point where
    // the segment meets the plane inside the triangle (its edges included).
    const double dp = n.dot(p - a), dq = n.dot(q - a);
    if (((dp <= 0 && dq >= 0) || (dp >= 0 && dq <= 0)) && dp != dq) {
      const double s = dp / (dp - dq);
      const Vec3 x = p + s * (q - p);
      if (n.dot((b - a).cross(x - a)) >= 0 && n.dot((c - b).cross(x - b)) >= 0 &&
          n.dot((a - c).cross(x - c)) >= 0)
        return {0, x, x, s};
    }
  }
  SegmentTriangleContact best;
  best.distance = std::numeric_limits<double>::infinity();
  auto consider = [&](const Vec3& on_segment, const Vec3& on_triangle, double s) {
    const double d = (on_segment - on_triangle).norm();
    if (d < best.distance) best = {d, on_segment, on_triangle, s};
  };
  if (!flat) {
    consider(p, closestPointOnTriangle(p, a, b, c), 0);
    consider(q, closestPointOnTriangle(q, a, b, c), 1);
  }
  // A flat triangle is the union of its edges: the edges alone give its distance.
  const std::array<Vec3, 3> v = {a, b, c};
  for (int k = 0; k < 3; ++k) {
    const Vec3& e0 = v[k];
    const Vec3& e1 = v[(k + 1) % 3];
    const auto [s, t] = closestSegmentSegment(p, q, e0, e1);
    consider(p + s * (q - p), e0 + t * (e1 - e0), s);
  }
  return best;
}

bool segmentMeetsTriangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c,
                          double margin) {
  return closestSegmentTriangle(p, q, a, b, c).distance <= margin + kTouchTolerance;
}

void TriangleGrid::build(const std::vector<Vec3>& points, const std::vector<Triangle>& triangles) {
  boxes_.clear();
  bounds_.setEmpty();
  boxes_.reserve(triangles.size());
  double mean_extent = 0;
  for (const Triangle& t : triangles) {
    Eigen::AlignedBox3d box(points[t[0]]);
    box.extend(points[t[1]]).extend(points[t[2]]);
    boxes_.push_back(box);
    bounds_.extend(box);
    mean_extent += box.sizes().maxCoeff();
  }
  cell_start_.assign(2, 0);
  cell_triangles_.clear();
  seen_.assign(triangles.size(), 0);
  query_ = 0;
  dims_ = {1, 1, 1};
  if (triangles.empty()) return;
  const Vec3 extent = bounds_.sizes();
  // Cells about the size of a triangle's box, at most about 8 per triangle.
  double h = mean_extent / double(triangles.size());
  if (!(h > 0)) h = extent.maxCoeff() > 0 ? extent.maxCoeff() : 1.0;
  const double max_cells = 8.0 * double(triangles.size()) + 8;
  for (int attempt = 0; attempt < 2; ++attempt) {
    double cells = 1;
    for (int k = 0; k < 3; ++k) {
      dims_[k] = std::max(1, int(std::min(std::ceil(extent[k] / h), 1024.0)));
      cells *= dims_[k];
    }
    if (cells <= max_cells) break;
    h *= std::cbrt(cells / max_cells) * 1.01;
  }
  for (int k = 0; k < 3; ++k) cell_size_[k] = extent[k] > 0 ? extent[k] / dims_[k] : 1.0;
  const std::size_t cells = std::size_t(dims_[0]) * dims_[1] * dims_[2];
  // Two passes: count per cell, then fill (compressed rows).
  std::vector<Index> count(cells + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<Index> next;
    if (pass == 1) {
      cell_start_.assign(cells + 1, 0);
      for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] = cell_start_[c] + count[c];
      cell_triangles_.assign(cell_start_.back(), 0);
      next.assign(cell_start_.begin(), cell_start_.end() - 1);
    }
    for (Index t = 0; t < Index(boxes_.size()); ++t) {
      const auto lo = cellOf(boxes_[t].min()), hi = cellOf(boxes_[t].max());
      for (int k = lo[2]; k <= hi[2]; ++k)
        for (int j = lo[1]; j <= hi[1]; ++j)
          for (int i = lo[0]; i <= hi[0]; ++i) {
            const std::size_t c = cellIndex(i, j, k);
            if (pass == 0)
              ++count[c];
            else
              cell_triangles_[next[c]++] = t;
          }
    }
  }
}

std::size_t TriangleGrid::cellIndex(int i, int j, int k) const {
  return (std::size_t(k) * dims_[1] + std::size_t(j)) * dims_[0] + std::size_t(i);
}

std::array<int, 3> TriangleGrid::cellOf(const Vec3& x) const {
  std::array<int, 3> cell;
  for (int k = 0; k < 3; ++k) {
    const double u = std::floor((x[k] - bounds_.min()[k]) / cell_size_[k]);
    cell[k] = int(std::clamp(u, 0.0, double(dims_[k] - 1)));
  }
  return cell;
}

void TriangleGrid::candidates(const Vec3& lo, const Vec3& hi, std::vector<Index>& out) {
  out.clear();
  const Eigen::AlignedBox3d query(lo, hi);
  if (boxes_.empty() || !bounds_.intersects(query)) return;
  if (++query_ == 0) {  // wrapped: forget the old marks
    std::fill(seen_.begin(), seen_.end(), 0u);
    query_ = 1;
  }
  const auto a = cellOf(lo), b = cellOf(hi);
  for (int k = a[2]; k <= b[2]; ++k)
    for (int j = a[1]; j <= b[1]; ++j)
      for (int i = a[0]; i <= b[0]; ++i) {
        const std::size_t c = cellIndex(i, j, k);
        for (Index n = cell_start_[c]; n < cell_start_[c + 1]; ++n) {
          const Index t = cell_triangles_[n];
          if (seen_[t] == query_) continue;
          seen_[t] = query_;
          if (boxes_[t].intersects(query)) out.push_back(t);
        }
      }
  std::sort(out.begin(), out.end());
}

}  // namespace haystack::components
