#include "tools/mesh/surface_volume_mesher.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include <gmsh.h>

#include "tools/mesh/gmsh_session.h"

namespace haystack::tools::mesh {

std::string triangleIndexError(const SurfaceMesh& surface) {
  for (const Tri& t : surface.triangles)
    for (std::size_t v : t)
      if (v >= surface.points.size())
        return "a triangle refers to vertex " + std::to_string(v) + " of a surface of " +
               std::to_string(surface.points.size());
  return "";
}

GeneratedMesh meshEnclosedVolume(const SurfaceMesh& surface, std::size_t target_elements) {
  if (target_elements == 0) throw MeshGenerationError("the element count must be > 0");
  if (surface.triangles.empty()) throw MeshGenerationError("the surface has no triangles");
  if (const std::string error = triangleIndexError(surface); !error.empty())
    throw MeshGenerationError(error);
  if (const std::size_t open = openEdgeCount(surface.triangles); open > 0)
    throw MeshGenerationError("the surface is not closed: " + std::to_string(open) +
                              " edges are not shared by exactly two triangles");
  const double volume = enclosedVolume(surface);
  if (!(volume > 0))
    throw MeshGenerationError("the surface encloses no volume (" + std::to_string(volume) +
                              " m³): are its normals inward?");
  // Only the vertices of triangles go to Gmsh (tags 1..n in the input's order).
  std::vector<std::size_t> tag_of(surface.points.size(), 0);
  for (const Tri& t : surface.triangles)
    for (std::size_t v : t) tag_of[v] = 1;
  std::vector<std::size_t> node_tags;
  std::vector<double> coords;
  Vec3 lo, hi;
  lo.fill(std::numeric_limits<double>::infinity());
  hi.fill(-std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < surface.points.size(); ++i) {
    if (!tag_of[i]) continue;
    tag_of[i] = node_tags.size() + 1;
    node_tags.push_back(tag_of[i]);
    for (int k = 0; k < 3; ++k) {
      coords.push_back(surface.points[i][k]);
      lo[k] = std::min(lo[k], surface.points[i][k]);
      hi[k] = std::max(hi[k], surface.points[i][k]);
    }
  }
  std::vector<std::size_t> triangle_nodes;
  triangle_nodes.reserve(3 * surface.triangles.size());
  for (const Tri& t : surface.triangles)
    for (std::size_t v : t) triangle_nodes.push_back(tag_of[v]);
  // As in generateMesh: coarser than half the thinnest extent, Gmsh may fail to fill the volume.
  const double coarsest = 0.5 * std::min({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});

  GmshSession session;
  return withGmshErrors([&] {
    // Gmsh's mesh::clear() also takes away what the discrete curves' and surfaces' geometry
    // rests on (a second pass then fails to recover their edges): each pass builds the model
    // again from the triangles.
    auto build = [&] {
      gmsh::model::remove();
      gmsh::model::add("haystack");
      const int input = gmsh::model::addDiscreteEntity(2);
      gmsh::model::mesh::addNodes(2, input, node_tags, coords);
      gmsh::model::mesh::addElementsByType(input, 2, {}, triangle_nodes);
      // Patches split at the feature edges and cut further until each has a single
      // parametrisation (a disk), which the remeshing works in; the input triangles stay the
      // shape. Without the cuts Gmsh keeps a closed smooth surface's triangles as they are.
      gmsh::model::mesh::classifySurfaces(kFeatureAngle, true, true, std::numbers::pi);
      gmsh::model::mesh::createGeometry();
      gmsh::vectorpair patches;
      gmsh::model::getEntities(patches, 2);
      std::vector<int> patch_tags;
      for (const auto& [dim, tag] : patches) patch_tags.push_back(tag);
      const int shell = gmsh::model::geo::addSurfaceLoop(patch_tags);
      gmsh::model::geo::addVolume({shell});
      gmsh::model::geo::synchronize();
    };
    gmsh::option::setNumber("Mesh.MeshSizeFromPoints", 0);
    gmsh::option::setNumber("Mesh.MeshSizeFromCurvature", 0);
    gmsh::option::setNumber("Mesh.MeshSizeExtendFromBoundary", 0);
    gmsh::option::setNumber("Mesh.Algorithm3D", 1);  // Delaunay
    gmsh::option::setNumber("Mesh.Optimize", 1);
    // Optimise every tetrahedron of quality under 0.5 rather than 0.3: these walls are two or
    // three elements thick, their tetrahedra mostly on surface nodes that stay fixed, and the
    // wider net gives the optimiser's swaps more room (worst radius ratio 0.13 → 0.23 on a
    // 2 cm tube wall, 0.18 → 0.22 on patient 1's).
    gmsh::option::setNumber("Mesh.OptimizeThreshold", 0.5);
    // At the regular tetrahedron's edge these meshes come out with about 0.57 times the count
    // (the liver, a CT-like torso wall): start at the size that corrects it, since every pass
    // classifies the surface again (seconds for tens of thousands of triangles).
    GeneratedMesh result = meshToTargetCount(0.83 * regularTetrahedronEdge(volume, target_elements),
                                             coarsest, target_elements, build);
    // Gmsh's optimiser leaves flat tetrahedra on four boundary nodes (seen on a CT-like torso).
    auto extract = [] {
      TetMesh mesh = extractTetMesh();
      peelBoundarySlivers(mesh);
      return mesh;
    };
    result.mesh = extract();
    // A poor element left is on surface nodes by a rim, where the surface mesh decides its
    // shape: the final size once more with MeshAdapt's surface meshes (better near rims on these
    // walls, 4-7 times slower, so only then), kept if better and still near the target.
    const double worst = computeQuality(result.mesh).min_radius_ratio;
    if (worst < kWantedRadiusRatio) {
      gmsh::option::setNumber("Mesh.Algorithm", 1);  // MeshAdapt
      const std::size_t count = meshAtSize(result.mesh_size, build);
      if (std::abs(double(count) / double(target_elements) - 1) <= 0.03) {
        TetMesh retry = extract();
        if (computeQuality(retry).min_radius_ratio > worst) {
          result.mesh = std::move(retry);
          ++result.passes;
        }
      }
    }
    return result;
  });
}

}  // namespace haystack::tools::mesh
