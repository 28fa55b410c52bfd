#pragma once

#include <vector>

#include "components/engine/region_of_interest.h"

namespace haystack::components {

/// Selects the points inside one or more balls (SOFA's SphereROI): `centers` (n_s x 3), metres,
/// world frame, and `radii` in metres, one per center or one for all. A point is selected when
/// its distance to some center is at most that center's radius (boundary included).
class SphereROI : public RegionOfInterest {
 public:
  SphereROI();

 protected:
  bool checkRegion() override;
  bool contains(const Vec3& p) const override;

 private:
  Data<std::vector<Vec3>> centers_;
  Data<std::vector<double>> radii_;
  Data<bool> draw_sphere_;
};

}  // namespace haystack::components
