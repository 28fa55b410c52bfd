#pragma once

#include <vector>

#include "framework/base_mechanical_state.h"
#include "framework/component.h"
#include "framework/data.h"
#include "framework/link.h"

namespace haystack::components {

/// The points an engine works on: `position` when given, otherwise those of `state` or, when
/// null, of the engine's node's MechanicalObject, which must come before the engine in the node.
/// Reports with engine.error() and returns false when there are none.
bool engineInputPoints(const Component& engine, const Data<std::vector<Vec3>>& position,
                       BaseMechanicalState* state, std::vector<Vec3>& points);

/// The common part of the region-of-interest engines (BoxROI, SphereROI): selects the points
/// (and tetrahedra) that lie in a region, so that a FixedConstraint or a force field can link to
/// `@roi.indices`. Computed at init(); reinit() recomputes after the region was edited from code
/// (then Scene::reinit() passes the new indices on to the components linked to them).
///
/// Inputs: `position` (n), metres, world frame; when not given, the points of the mechanical
/// state of this node as they are at init (the ROI must then come after it in the node).
/// `tetrahedra` (n_tet x 4), optional.
/// Outputs: `indices` (sorted, each point once), `pointsInROI` (their positions),
/// `tetrahedronIndices` (tetrahedra with all four points in the region), `tetrahedraInROI`.
/// Regions are closed: a point on the boundary is inside.
class RegionOfInterest : public Component {
 public:
  RegionOfInterest();
  void init() override;

  const std::vector<Index>& indices() const { return *indices_; }
  const std::vector<Index>& tetrahedronIndices() const { return *tetrahedron_indices_; }

 protected:
  /// Checks the region's own fields; reports with error() and returns false when invalid.
  virtual bool checkRegion() = 0;
  /// Whether p (metres, world frame) is in the region (closed).
  virtual bool contains(const Vec3& p) const = 0;

 private:
  Data<std::vector<Vec3>> position_;
  Data<std::vector<Tetrahedron>> tetrahedra_;
  Data<std::vector<Index>> indices_;
  Data<std::vector<Vec3>> points_in_roi_;
  Data<std::vector<Index>> tetrahedron_indices_;
  Data<std::vector<Tetrahedron>> tetrahedra_in_roi_;
  Link<BaseMechanicalState> mstate_;
};

}  // namespace haystack::components
