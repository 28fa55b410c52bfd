#pragma once

#include <array>
#include <vector>

#include "framework/types.h"

namespace haystack::components {

/// Where a segment and a triangle come closest (world frame, m).
struct SegmentTriangleContact {
  double distance = 0;  // m, 0 when the segment crosses or touches the triangle
  Vec3 on_segment = Vec3::Zero();
  Vec3 on_triangle = Vec3::Zero();  // the same point as on_segment when they cross
  double segment_parameter = 0;     // in [0, 1]: on_segment = p + s (q - p)
};

/// The closest points of the segment [p, q] and the triangle (a, b, c) (degenerate segments
/// and triangles included). When the segment crosses the triangle's interior, distance 0 and
/// the crossing point; otherwise the nearest pair is between an end of the segment and the
/// triangle, or between the segment and an edge of the triangle, and all five are tried.
SegmentTriangleContact closestSegmentTriangle(const Vec3& p, const Vec3& q, const Vec3& a,
                                              const Vec3& b, const Vec3& c);

/// Distance under which a segment counts as touching a triangle, m: a picometre, so that a
/// segment through an edge or a vertex, or ending on the surface, touches it whatever the
/// rounding of the crossing test.
inline constexpr double kTouchTolerance = 1e-12;

/// Whether the segment [p, q] crosses or touches the triangle (a, b, c), or comes within
/// `margin` (m, >= 0) of it.
bool segmentMeetsTriangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c,
                          double margin = 0);

/// The point of the triangle (a, b, c) nearest to x (Ericson, Real-Time Collision Detection,
/// §5.1.5).
Vec3 closestPointOnTriangle(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c);

/// Closest points of the segments [p1, q1] and [p2, q2]: their parameters s, t in [0, 1]
/// (Ericson §5.1.9).
std::array<double, 2> closestSegmentSegment(const Vec3& p1, const Vec3& q1, const Vec3& p2,
                                            const Vec3& q2);

/// A uniform grid over the bounding box of a triangle set: each cell lists the triangles whose
/// bounding box overlaps it, so that a query box looks only at the triangles near it. Built in
/// O(triangles); cells about the size of a triangle, at most about 8 per triangle.
class TriangleGrid {
 public:
  /// Indexes `triangles` (indices into `points`, all valid) at the positions `points`.
  void build(const std::vector<Vec3>& points, const std::vector<Triangle>& triangles);
  bool empty() const { return boxes_.empty(); }
  /// The bounding box of all the triangles.
  const Eigen::AlignedBox3d& bounds() const { return bounds_; }

  /// The triangles whose bounding box overlaps the box [lo, hi], each once, in increasing order
  /// of index (so that the results do not depend on the grid's layout).
  void candidates(const Vec3& lo, const Vec3& hi, std::vector<Index>& out);

 private:
  std::array<int, 3> cellOf(const Vec3& x) const;
  /// The index of cell (i, j, k) in cell_start_.
  std::size_t cellIndex(int i, int j, int k) const;

  Eigen::AlignedBox3d bounds_;
  std::vector<Eigen::AlignedBox3d> boxes_;  // per triangle
  Vec3 cell_size_ = Vec3::Ones();           // m
  std::array<int, 3> dims_ = {1, 1, 1};
  std::vector<Index> cell_start_;      // (cells + 1): CSR offsets into cell_triangles_
  std::vector<Index> cell_triangles_;  // triangle indices, by cell
  std::vector<unsigned> seen_;         // per triangle: the query that last listed it
  unsigned query_ = 0;
};

}  // namespace haystack::components
