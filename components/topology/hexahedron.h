#pragma once

#include <array>

#include "framework/types.h"

namespace haystack::components {

/// Eight point indices, VTK's and Gmsh's order: the bottom face 0 1 2 3 (counter-clockwise seen
/// from above), then the top face 4 5 6 7 above it.
using Hexahedron = std::array<Index, 8>;

}  // namespace haystack::components
