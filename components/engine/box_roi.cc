#include "components/engine/box_roi.h"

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
    for (int k = 0; k < 3; ++k)
      if (!(box[k] <= box[k + 3])) {
        error(box_, "box " + std::to_string(b) + ": " + kAxis[k] + "min " + number(box[k]) +
                        " is greater than " + kAxis[k] + "max " + number(box[k + 3]));
        return false;
      }
  }
  return true;
}

bool BoxROI::contains(const Vec3& p) const {
  for (const Vec6& box : *box_)
    if (p.x() >= box[0] && p.y() >= box[1] && p.z() >= box[2] && p.x() <= box[3] &&
        p.y() <= box[4] && p.z() <= box[5])
      return true;
  return false;
}

}  // namespace haystack::components
