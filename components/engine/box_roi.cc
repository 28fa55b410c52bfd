#include "components/engine/box_roi.h"

#include <algorithm>
#include <cmath>

#include <string>

namespace haystack::components {

namespace {

std::string number(double v) {
  std::string out;
  detail::appendDouble(out, v);
  return out;
}

}  // namespace

BoxROI::BoxROI()
    : box_(this, "box", {}, "m",
           "boxes, 6 numbers each: xmin ymin zmin xmax ymax zmax (n_box x 6), world frame"),
      draw_boxes_(this, "drawBoxes", false, "", "SOFA's display flag (accepted, not used)") {}

bool BoxROI::checkRegion() {
  if (box_->empty()) {
    error(box_, "expected at least one box (6 numbers: xmin ymin zmin xmax ymax zmax)");
    return false;
  }
  static const char* kAxis[] = {"x", "y", "z"};
  for (std::size_t b = 0; b < box_->size(); ++b) {
    const Vec6& box = (*box_)[b];
    for (int k = 0; k < 6; ++k)
      if (!std::isfinite(box[k])) {
        error(box_, "box " + std::to_string(b) + ": " + kAxis[k % 3] + " " + number(box[k]) +
                        " is not a finite number");
        return false;
      }
  }
  return true;
}

bool BoxROI::contains(const Vec3& p) const {
  // The two corners in either order, as SOFA reads them (it swaps a min above its max).
  for (const Vec6& box : *box_) {
    bool inside = true;
    for (int k = 0; k < 3 && inside; ++k)
      inside = p[k] >= std::min(box[k], box[k + 3]) && p[k] <= std::max(box[k], box[k + 3]);
    if (inside) return true;
  }
  return false;
}

}  // namespace haystack::components
