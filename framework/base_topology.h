#pragma once

#include <vector>

#include "framework/component.h"
#include "framework/types.h"

namespace haystack {

/// Mesh connectivity (and possibly rest positions) that force fields, masses and exporters read.
class BaseTopology : public Component {
 public:
  virtual const std::vector<Vec3>& positions() const = 0;
  virtual const std::vector<Edge>& edges() const = 0;
  virtual const std::vector<Triangle>& triangles() const = 0;
  virtual const std::vector<Quad>& quads() const = 0;
  virtual const std::vector<Tetrahedron>& tetrahedra() const = 0;
  /// Number of points the connectivity refers to (largest index + 1, or positions().size()).
  virtual Index numPoints() const = 0;
};

}  // namespace haystack
