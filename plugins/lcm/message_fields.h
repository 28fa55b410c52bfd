#pragma once

// Filling lcm-gen fields from the project's types.

#include "framework/types.h"

namespace haystack::lcmio {

/// A Vec3 into a `double name[3]` field.
inline void setVec3(double (&out)[3], const Vec3& v) {
  for (int i = 0; i < 3; ++i) out[i] = v[i];
}

}  // namespace haystack::lcmio
