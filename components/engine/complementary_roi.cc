#include "components/engine/complementary_roi.h"

#include <string>

#include "components/engine/region_of_interest.h"

namespace haystack::components {

ComplementaryROI::ComplementaryROI()
    : position_(
          this, "position", {}, "m",
          "the points (n x 3), world frame; default: those of this node's MechanicalObject at "
          "init"),
      nb_set_(this, "nbSet", 0, "", "number of index sets used (setS1 .. setS<nbSet>), 0 to 8",
              check::nonNegativeInteger),
      indices_(this, "indices", {}, "",
               "output: indices of the points in none of the sets, sorted"),
      points_in_roi_(this, "pointsInROI", {}, "m", "output: those points (n_out x 3)") {
  for (int i = 1; i <= kMaxSets; ++i)
    sets_.push_back(std::make_unique<Data<std::vector<Index>>>(
        this, "setS" + std::to_string(i), std::vector<Index>{}, "",
        "index set " + std::to_string(i) + " (points to leave out), used when nbSet >= " +
            std::to_string(i) + "; alias setIndices" + std::to_string(i) + " (SOFA's newer name)"));
  for (int i = 1; i <= kMaxSets; ++i)
    addFieldAlias(sets_[i - 1].get(), "setIndices" + std::to_string(i));
}

void ComplementaryROI::init() {
  std::vector<Vec3> points;
  if (!engineInputPoints(*this, position_, nullptr, points)) return;
  if (*nb_set_ > kMaxSets) {
    error(nb_set_, "at most " + std::to_string(kMaxSets) + " sets (setS1 .. setS8), got " +
                       std::to_string(*nb_set_));
    return;
  }
  for (int i = *nb_set_; i < kMaxSets; ++i)
    if (sets_[i]->isSet()) {
      error(*sets_[i], "given, but nbSet is " + std::to_string(*nb_set_) +
                           ": set nbSet to at least " + std::to_string(i + 1));
      return;
    }
  std::vector<char> excluded(points.size(), 0);
  for (int i = 0; i < *nb_set_; ++i)
    for (Index v : **sets_[i]) {
      if (v >= points.size()) {
        error(*sets_[i], "index " + std::to_string(v) + ", but there are " +
                             std::to_string(points.size()) + " points");
        return;
      }
      excluded[v] = 1;
    }
  std::vector<Index> selected;
  std::vector<Vec3> selected_points;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!excluded[i]) {
      selected.push_back(static_cast<Index>(i));
      selected_points.push_back(points[i]);
    }
  indices_.setValue(std::move(selected));
  points_in_roi_.setValue(std::move(selected_points));
}

}  // namespace haystack::components
