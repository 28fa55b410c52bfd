#pragma once

#include <optional>
#include <string>
#include <vector>

#include "framework/base_mechanical_state.h"

namespace haystack::components {

/// A point of the needle's shaft: on element (element, element + 1) at parameter s ∈ [0, 1].
struct NeedlePoint {
  Index element = 0;
  double s = 0;
};

/// The needle side of NeedleInsertionConstraint's geometry: the shaft is the polyline of the
/// frame origins of a Rigid3d state whose nodes 0..n−1 lie along it, node n−1 the tip. Needle
/// coordinate σ (m): rest arc length from node 0. The axis of element (i, i+1) is the chord
/// x_{i+1} − x_i normalised; the tip axis is the last element's.
class NeedleShaft {
 public:
  NeedleShaft() = default;
  /// The shaft of `needle` (kept: it must outlive the shaft), from its rest positions. On
  /// fewer than 2 nodes or two consecutive nodes that coincide at rest, std::nullopt and
  /// `error` says so (a phrase naming the state).
  static std::optional<NeedleShaft> atRest(const MechanicalState<Rigid3Types>& needle,
                                           std::string& error);

  /// Number of nodes.
  Index nodes() const { return static_cast<Index>(arc_.size()); }
  /// Rest length, m.
  double length() const { return arc_.back(); }
  /// The tip's current position, m, world frame.
  Vec3 tip() const;
  /// The current axis of element (element, element + 1), unit.
  Vec3 elementAxis(Index element) const;
  /// The point of needle coordinate σ (m), clamped to the shaft.
  NeedlePoint pointAt(double sigma) const;
  /// Its current position, m, world frame.
  Vec3 position(const NeedlePoint& p) const;
  /// Needle coordinate (m) of the point of the shaft closest to p.
  double project(const Vec3& p) const;
  /// A unit vector perpendicular to the unit vector `axis`, continuous in it: built from the
  /// coordinate axis most nearly perpendicular to the needle at rest (a choice per axis, as
  /// "the least component of the current axis", flips where two components are equal, and the
  /// lateral forces kept for the warm start and the friction state would then be in another
  /// basis).
  Vec3 lateralDirection(const Vec3& axis) const;

 private:
  const MechanicalState<Rigid3Types>* needle_ = nullptr;
  std::vector<double> arc_;  // rest arc length at each node, m (n)
  Vec3 lateral_reference_ = Vec3::UnitY();
};

}  // namespace haystack::components
