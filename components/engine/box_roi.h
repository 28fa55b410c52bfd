#pragma once

#include <vector>

#include "components/engine/region_of_interest.h"

namespace haystack::components {

/// Selects the points inside one or more axis-aligned boxes (SOFA's BoxROI). `box` holds 6
/// numbers per box, `xmin ymin zmin xmax ymax zmax`, metres, world frame (n_box x 6): two
/// opposite corners, in either order per axis as SOFA takes them; a point is selected when it is
/// in any box, boundary included.
class BoxROI : public RegionOfInterest {
 public:
  BoxROI();

 protected:
  bool checkRegion() override;
  bool contains(const Vec3& p) const override;

 private:
  Data<std::vector<Vec6>> box_;
  Data<bool> draw_boxes_;
};

}  // namespace haystack::components
