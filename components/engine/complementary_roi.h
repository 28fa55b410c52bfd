#pragma once

#include <memory>
#include <vector>

#include "framework/component.h"
#include "framework/data.h"

namespace haystack::components {

/// Selects the points that are in none of the given index sets (SOFA's ComplementaryROI): e.g.
/// the nodes of an abdominal wall farther than 10 cm from the entry point are the complement of
/// a SphereROI of radius 10 cm around it (docs/architecture.md §3).
///
/// Inputs: `position` (n), metres, the points; `nbSet`, the number of sets used, 0 to 8;
/// `setS1` .. `setS8`, lists of indices into `position` (a set's index outside 0..n−1 is an
/// error, not ignored). Outputs: `indices` (sorted, each point once) and `pointsInROI` (their
/// positions). Computed at init(); reinit() recomputes.
class ComplementaryROI : public Component {
 public:
  static constexpr int kMaxSets = 8;

  ComplementaryROI();
  void init() override;

  const std::vector<Index>& indices() const { return *indices_; }

 private:
  Data<std::vector<Vec3>> position_;
  Data<int> nb_set_;
  std::vector<std::unique_ptr<Data<std::vector<Index>>>> sets_;  // setS1 .. setS8
  Data<std::vector<Index>> indices_;
  Data<std::vector<Vec3>> points_in_roi_;
};

}  // namespace haystack::components
