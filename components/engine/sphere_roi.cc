#include "components/engine/sphere_roi.h"

#include <string>

namespace haystack::components {

SphereROI::SphereROI()
    : centers_(this, "centers", {}, "m", "centers of the balls (n_s x 3), world frame"),
      radii_(this, "radii", {}, "m", "radii of the balls: one per center, or one for all",
             check::positiveNumbers),
      draw_sphere_(this, "drawSphere", false, "", "SOFA's display flag (accepted, not used)") {}

bool SphereROI::checkRegion() {
  if (centers_->empty()) {
    error(centers_, "expected at least one center");
    return false;
  }
  const std::size_t n = centers_->size();
  if (radii_->size() != n && radii_->size() != 1) {
    error(radii_, "expected " + std::to_string(n) + " radii (one per center) or one for all, got " +
                      std::to_string(radii_->size()));
    return false;
  }
  return true;
}

bool SphereROI::contains(const Vec3& p) const {
  const auto& r = *radii_;
  for (std::size_t s = 0; s < centers_->size(); ++s) {
    const double radius = r.size() == 1 ? r[0] : r[s];
    if ((p - (*centers_)[s]).squaredNorm() <= radius * radius) return true;
  }
  return false;
}

}  // namespace haystack::components
