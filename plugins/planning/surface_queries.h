#pragma once

// Geometric queries on a triangle surface for the planner's costs and strict constraints
// (docs/planning-static.md): the closest point to a point, the distance from a segment or a
// polyline, whether a segment meets the surface (and where first), inside/outside.
//
// A small AABB tree of our own: CGAL's and Embree's trees answer point queries (closest point,
// ray hits), not the exact segment-to-mesh distance that f1, f2 and the clearance constraints
// need; here the segment query is a branch and bound on exact segment-to-box distances, so its
// result is the exact minimum over the triangles (to rounding), not an approximation.
//
// Lengths in m, world frame. An index is read-only once built: its const queries may run on
// several threads at once.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "plugins/planning/planning_types.h"

namespace haystack::planning {

/// The point of a surface nearest to a query point.
struct SurfacePoint {
  Vec3 point = Vec3::Zero();    // m, on the surface
  Index triangle = 0;           // the triangle it lies on (index into the surface's triangles)
  double distance = kInfinity;  // m, from the query point; infinite when nothing was found
  Vec3 normal = Vec3::Zero();   // the triangle's unit normal as the triangle is oriented
  bool found() const { return distance < kInfinity; }
};

/// Where a segment (or a polyline) and a surface come closest.
struct SegmentSurfaceDistance {
  double distance = kInfinity;     // m, 0 when the segment crosses the surface
  Vec3 on_segment = Vec3::Zero();  // m
  Vec3 on_surface = Vec3::Zero();  // m, equal to on_segment when they cross
  double segment_parameter = 0;    // in [0, 1]: on_segment = a + s (b - a)
  Index triangle = 0;
  std::size_t segment = 0;  // polylines: the segment [p_i, p_i+1] it is on (0 for a segment)
  bool found() const { return distance < kInfinity; }
};

/// The first place, from the segment's start, where a segment meets a surface.
struct SegmentContact {
  bool found = false;
  /// In [0, 1], the smallest over the triangles met: where the segment crosses a triangle, or,
  /// for a triangle it only comes within the margin of, where it comes closest to it.
  double segment_parameter = 1;
  Vec3 point = Vec3::Zero();       // m, on the segment
  Vec3 on_surface = Vec3::Zero();  // m, the nearest point of that triangle
  double distance = kInfinity;     // m, from the segment to that triangle (0: crossing)
  Index triangle = 0;
};

/// A bounding-volume hierarchy (axis-aligned boxes, median splits, up to 4 triangles a leaf)
/// over a copy of a triangle surface. Built in O(n log n); a query visits O(log n) boxes on
/// well-spread meshes (thousands to hundreds of thousands of queries a second for 10^3–10^5
/// triangles; docs/planning-static.md has the figures).
class SurfaceIndex {
 public:
  SurfaceIndex() = default;
  explicit SurfaceIndex(const TriangleSurface& surface);
  SurfaceIndex(std::vector<Vec3> points, std::vector<Triangle> triangles);

  /// The same surface with its points moved (as many, same triangles): the tree's structure is
  /// kept and its boxes recomputed, O(n) instead of a new build (a deformed surface's index from
  /// the static one's; queries stay exact, only less tight if the motion is large).
  SurfaceIndex moved(std::vector<Vec3> points) const;

  bool empty() const { return triangles_.empty(); }
  std::size_t triangleCount() const { return triangles_.size(); }
  const std::vector<Vec3>& points() const { return points_; }
  const std::vector<Triangle>& triangles() const { return triangles_; }
  /// The box of all the triangles (empty box when there are none).
  const Eigen::AlignedBox3d& bounds() const { return bounds_; }
  /// The unit normal of a triangle as it is oriented (zero for a degenerate one).
  Vec3 triangleNormal(Index triangle) const;

  /// The surface point nearest to x; not found when the surface is empty or farther than
  /// max_distance (m).
  SurfacePoint closestPoint(const Vec3& x, double max_distance = kInfinity) const;

  /// The exact distance from the segment [a, b] to the surface with both closest points; not
  /// found when the surface is farther than max_distance (m), which makes bounded queries cheap.
  SegmentSurfaceDistance segmentDistance(const Vec3& a, const Vec3& b,
                                         double max_distance = kInfinity) const;
  /// The same for the polyline p_0, p_1, ... (at least one point; one point is a point query).
  SegmentSurfaceDistance polylineDistance(const std::vector<Vec3>& polyline,
                                          double max_distance = kInfinity) const;

  /// Whether the segment [a, b] crosses or touches the surface, or comes within margin (m, >= 0)
  /// of it (components::kTouchTolerance included, so that a segment ending on it counts).
  bool segmentMeets(const Vec3& a, const Vec3& b, double margin = 0) const;
  /// The first contact from a of the segment with the surface within margin (see
  /// SegmentContact); not found when segmentMeets is false.
  SegmentContact firstContact(const Vec3& a, const Vec3& b, double margin = 0) const;

  /// The generalised winding number at p (Σ of the triangles' signed solid angles / 4π): about
  /// ±1 inside a closed surface (the sign is its orientation), 0 outside; in between for an open
  /// one. O(n): exact and robust, for occasional queries.
  double windingNumber(const Vec3& p) const;
  /// Whether p is inside the closed surface, whatever its orientation: the signed crossings of
  /// a ray from p through the tree (O(log n)); a ray that grazes an edge or a vertex is replaced
  /// by another, and after several the winding number decides.
  bool contains(const Vec3& p) const;

 private:
  struct Node {
    Eigen::AlignedBox3d box;
    std::uint32_t first = 0;  // leaf: first triangle in order_; inner: the right child's index
    std::uint32_t count = 0;  // leaf: number of triangles (> 0); inner: 0 (left child = this + 1)
  };

  void build();
  std::uint32_t buildNode(std::uint32_t begin, std::uint32_t end,
                          const std::vector<Vec3>& centroids);
  /// The signed number of crossings of the ray p + t dir (t > 0) with the surface, or false
  /// when the ray comes too near an edge or a vertex to be trusted.
  bool rayCrossings(const Vec3& p, const Vec3& dir, int& crossings) const;

  std::vector<Vec3> points_;
  std::vector<Triangle> triangles_;
  std::vector<Node> nodes_;
  std::vector<Index> order_;  // triangles in leaf order
  Eigen::AlignedBox3d bounds_;
};

/// The generalised winding number at p of the triangles (see SurfaceIndex::windingNumber).
double windingNumber(const std::vector<Vec3>& points, const std::vector<Triangle>& triangles,
                     const Vec3& p);

/// The squared distance from the segment [a, b] to the box (0 when they meet): exact, by
/// minimising the piecewise quadratic along the segment between the box's slab crossings.
double segmentBoxSquaredDistance(const Vec3& a, const Vec3& b, const Eigen::AlignedBox3d& box);

}  // namespace haystack::planning
