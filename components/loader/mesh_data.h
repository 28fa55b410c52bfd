#pragma once

#include <vector>

#include "components/topology/hexahedron.h"
#include "framework/types.h"

namespace haystack::components {

/// A mesh as read from a file, before any per-instance transform: read-only once made, shared
/// between the instances of a scene through the ResourceCache.
///
/// Indices are 0-based into `positions`. Coordinates are in the file's length unit (loaders do not
/// convert units). Element orientation is as written in the file.
struct MeshData {
  /// Gmsh's tags of each element, parallel to the element list they describe; empty when the file
  /// has none (VTK, OBJ, STL). 0 where an element has no such tag.
  struct Tags {
    std::vector<int> physical;  // physical group (Gmsh: first tag of the element, or its entity's)
    std::vector<int> elementary;  // elementary entity (geometric entity the element belongs to)
  };

  std::vector<Vec3> positions;          // (n x 3) vertex coordinates
  std::vector<Edge> edges;              // (n_e x 2) line segments
  std::vector<Triangle> triangles;      // (n_t x 3)
  std::vector<Quad> quads;              // (n_q x 4)
  std::vector<Tetrahedron> tetrahedra;  // (n_tet x 4)
  std::vector<Hexahedron> hexahedra;    // (n_hex x 8)

  Tags edge_tags;
  Tags triangle_tags;
  Tags quad_tags;
  Tags tetrahedron_tags;
  Tags hexahedron_tags;
};

}  // namespace haystack::components
