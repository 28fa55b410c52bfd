#pragma once

#include <array>
#include <optional>

#include "components/constraint/tissue_patch.h"
#include "components/topology/topology_container.h"
#include "framework/base_mechanical_state.h"

namespace haystack::components {

/// A material point of a tissue: its tetrahedron and barycentric weights (sum 1), and, with a
/// spread radius > 0, the patch of nodes its rows act on (empty: the tetrahedron's nodes).
struct TissuePoint {
  Index tetrahedron = 0;
  std::array<Index, 4> nodes{};
  std::array<double, 4> weights{};
  TissuePatch patch;
};

/// A material point of a tissue's boundary: a boundary triangle and barycentric weights (sum 1),
/// and, with a spread radius > 0, the patch of nodes its rows act on (empty: the triangle's
/// nodes).
struct SurfacePoint {
  Index triangle = 0;  // index in TopologyContainer::boundaryTriangles()
  std::array<double, 3> weights{};
  TissuePatch patch;
};

/// The tissue side of NeedleInsertionConstraint's geometry: where points are in a tissue (a
/// Vec3d state and its tetrahedra, whose boundary is the puncturable surface) at its current
/// positions, the positions of material points, and the patches their loads spread over
/// (tissue_patch.h). Searches scan the tetrahedra and boundary triangles in order (the first
/// found wins), a hint tried first.
class TissuePointLocator {
 public:
  TissuePointLocator() = default;
  /// `tissue` and `topology` are kept (they must outlive the locator); spread_radius: m, ≥ 0
  /// (0: points act on their tetrahedron's or triangle's nodes).
  TissuePointLocator(const MechanicalState<Vec3Types>& tissue, const TopologyContainer& topology,
                     double spread_radius);

  /// The position of a material point at the tissue's current positions, m, world frame.
  Vec3 position(const TissuePoint& p) const;
  Vec3 position(const SurfacePoint& p) const;
  /// The tetrahedron containing p (weights ≥ −1e-9), `hint` tried first; std::nullopt when p is
  /// in none.
  std::optional<TissuePoint> containing(const Vec3& p, Index hint) const;
  /// The tetrahedron containing p or, when p is in none, the one it is least outside of, with
  /// extrapolated weights.
  TissuePoint nearest(const Vec3& p, Index hint) const;
  /// `point` with its patch over the ball of the spread radius about its position (no patch when
  /// the radius is 0 or the ball holds too few nodes).
  TissuePoint spread(TissuePoint point) const;
  /// The boundary triangle facing against `axis` (unit) that the line through `tip` along it
  /// meets nearest to the tip, the point where it meets it (within 1e-9 of its edges), and that
  /// point's patch; std::nullopt when the line meets none.
  std::optional<SurfacePoint> alongAxis(const Vec3& tip, const Vec3& axis) const;

 private:
  /// The first tetrahedron found holding p, `hint` tried first, else the one p is least outside
  /// of among those tried; `boxed`: try only those whose bounding box holds p.
  TissuePoint locate(const Vec3& p, Index hint, bool boxed) const;

  const MechanicalState<Vec3Types>* tissue_ = nullptr;
  const TopologyContainer* topology_ = nullptr;
  double spread_radius_ = 0;  // m
};

}  // namespace haystack::components
