#include "components/engine/region_of_interest.h"

#include <algorithm>
#include <string>

#include "framework/node.h"

namespace haystack::components {

bool engineInputPoints(const Component& engine, const Data<std::vector<Vec3>>& position,
                       BaseMechanicalState* state, std::vector<Vec3>& points) {
  if (position.isSet()) {
    points = *position;
    return true;
  }
  // The state's points at init: it must already be initialised, so it has to come before the
  // engine in the node (SOFA scenes write it that way).
  Node* node = engine.node();
  if (!state && node) {
    state = node->get<BaseMechanicalState>();
    if (state) {
      const auto& all = node->components();
      const auto self = std::find_if(all.begin(), all.end(),
                                     [&engine](const auto& c) { return c.get() == &engine; });
      const auto other =
          std::find_if(all.begin(), all.end(), [state](const auto& c) { return c.get() == state; });
      if (other > self) {
        engine.error(position, "no position given, and " + state->path() +
                                   " comes after this engine: put the engine after it, or link "
                                   "position=\"@" +
                                   state->name() + ".position\"");
        return false;
      }
    }
  }
  if (!state) {
    engine.error(position, "no position given and no MechanicalObject in this node");
    return false;
  }
  points = state->points();
  return true;
}

RegionOfInterest::RegionOfInterest()
    : position_(this, "position", {}, "m",
                "input points (n x 3), world frame; default: the points of this node's "
                "MechanicalObject at init"),
      tetrahedra_(this, "tetrahedra", {}, "", "input tetrahedra (n_tet x 4), optional"),
      indices_(this, "indices", {}, "", "output: indices of the points in the region, sorted"),
      points_in_roi_(this, "pointsInROI", {}, "m", "output: the points in the region (n_in x 3)"),
      tetrahedron_indices_(this, "tetrahedronIndices", {}, "",
                           "output: indices of the tetrahedra with all four points in the region"),
      tetrahedra_in_roi_(this, "tetrahedraInROI", {}, "",
                         "output: the tetrahedra with all four points in the region"),
      mstate_(this, "mstate", "mechanical state",
              "where the points come from when `position` is not given (default: this node's)") {}

void RegionOfInterest::init() {
  if (!checkRegion()) return;
  std::vector<Vec3> points;
  if (!engineInputPoints(*this, position_, mstate_.get(), points)) return;

  std::vector<char> inside(points.size(), 0);
  std::vector<Index> selected;
  std::vector<Vec3> selected_points;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (contains(points[i])) {
      inside[i] = 1;
      selected.push_back(static_cast<Index>(i));
      selected_points.push_back(points[i]);
    }

  std::vector<Index> tet_indices;
  std::vector<Tetrahedron> tets_in;
  const auto& tets = *tetrahedra_;
  for (std::size_t t = 0; t < tets.size(); ++t) {
    bool all_in = true;
    for (Index v : tets[t]) {
      if (v >= points.size()) {
        error(tetrahedra_, "tetrahedron " + std::to_string(t) + " refers to point " +
                               std::to_string(v) + ", but there are " +
                               std::to_string(points.size()) + " points");
        return;
      }
      all_in = all_in && inside[v];
    }
    if (all_in) {
      tet_indices.push_back(static_cast<Index>(t));
      tets_in.push_back(tets[t]);
    }
  }
  indices_.setValue(std::move(selected));
  points_in_roi_.setValue(std::move(selected_points));
  tetrahedron_indices_.setValue(std::move(tet_indices));
  tetrahedra_in_roi_.setValue(std::move(tets_in));
}

}  // namespace haystack::components
