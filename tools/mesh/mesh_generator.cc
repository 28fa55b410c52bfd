#include "tools/mesh/mesh_generator.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <gmsh.h>

#include "tools/mesh/gmsh_session.h"

namespace haystack::tools::mesh {

namespace {

/// Builds the shape's geometry; returns its volume in m³ and its smallest extent (m).
double buildGeometry(const MeshRequest& request, double& smallest_extent) {
  namespace occ = gmsh::model::occ;
  int volume = 0;
  switch (request.shape) {
    case Shape::kBox: {
      const auto& s = request.box_size;
      volume = occ::addBox(0, 0, 0, s[0], s[1], s[2]);
      break;
    }
    case Shape::kOrgan: {
      volume = occ::addSphere(0, 0, 0, 1);
      const auto& a = request.organ.semi_axes;
      occ::dilate({{3, volume}}, 0, 0, 0, a[0], a[1], a[2]);
      break;
    }
    case Shape::kSlab: {
      // Sectors of two cylinders about z, opening angle from +x towards +y, then turned so that
      // the axis is along x and the sector is centred on +z.
      const SlabShape& slab = request.slab;
      const double angle = slab.outer_arc / slab.outer_radius;
      const double half = slab.length / 2;
      const int outer =
          occ::addCylinder(0, 0, -half, 0, 0, slab.length, slab.outer_radius, -1, angle);
      const int inner = occ::addCylinder(0, 0, -half, 0, 0, slab.length,
                                         slab.outer_radius - slab.thickness, -1, angle);
      gmsh::vectorpair out;
      std::vector<gmsh::vectorpair> map;
      occ::cut({{3, outer}}, {{3, inner}}, out, map);
      if (out.size() != 1) throw MeshGenerationError("the slab's boolean cut failed");
      volume = out[0].second;
      const double pi = std::numbers::pi;
      occ::rotate(out, 0, 0, 0, 0, 0, 1, pi / 2 - angle / 2);  // centred on +y
      occ::rotate(out, 0, 0, 0, 1, 0, 0, pi / 2);              // +y → +z, axis z → -y
      occ::rotate(out, 0, 0, 0, 0, 0, 1, pi / 2);              // axis -y → x
      occ::translate(out, 0, 0, -slab.outer_radius);           // apex of the skin at the origin
      break;
    }
  }
  occ::synchronize();
  double xmin, ymin, zmin, xmax, ymax, zmax;
  occ::getBoundingBox(3, volume, xmin, ymin, zmin, xmax, ymax, zmax);
  smallest_extent = std::min({xmax - xmin, ymax - ymin, zmax - zmin});
  double mass = 0;
  occ::getMass(3, volume, mass);
  if (!(mass > 0)) throw MeshGenerationError("the geometry has no volume");
  return mass;
}

}  // namespace

Vec3 warpOrgan(const Vec3& p, const OrganShape& shape) {
  const double u = p[0] / shape.semi_axes[0];  // -1 at the right lobe's end, +1 at the left's
  // Thickness tapers from the right lobe to the left; the middle is lifted (domed top, concave
  // visceral face); the left lobe is slightly narrower. Shears stay under ~0.35 (defaults).
  const double thickness = 1.0 - shape.taper * u;
  const double width = 1.0 - shape.narrowing * u;
  const double lift = shape.lift * (1.0 - u * u);  // m
  return {p[0], p[1] * width, p[2] * thickness + lift};
}

Vec3 unwarpOrgan(const Vec3& q, const OrganShape& shape) {
  const double u = q[0] / shape.semi_axes[0];  // x is unchanged by the warp
  const double thickness = 1.0 - shape.taper * u;
  const double width = 1.0 - shape.narrowing * u;
  const double lift = shape.lift * (1.0 - u * u);
  return {q[0], q[1] / width, (q[2] - lift) / thickness};
}

GeneratedMesh generateMesh(const MeshRequest& request) {
  if (request.target_elements == 0) throw MeshGenerationError("the element count must be > 0");
  const SlabShape& slab = request.slab;
  if (request.shape == Shape::kSlab &&
      !(slab.thickness > 0 && slab.outer_radius > slab.thickness && slab.length > 0 &&
        slab.outer_arc > 0 && slab.outer_arc < 2 * std::numbers::pi * slab.outer_radius))
    throw MeshGenerationError(
        "the slab needs outer radius > thickness > 0, a length > 0 and an "
        "arc in (0, 2 pi outer radius)");
  const OrganShape& organ = request.organ;
  if (request.shape == Shape::kOrgan &&
      !(organ.semi_axes[0] > 0 && organ.semi_axes[1] > 0 && organ.semi_axes[2] > 0 &&
        std::abs(organ.taper) < 0.5 && std::abs(organ.narrowing) < 0.5))
    throw MeshGenerationError("the organ needs semi-axes > 0 and |taper|, |narrowing| < 0.5");
  GmshSession session;
  return withGmshErrors([&] {
    double smallest_extent = 0;
    const double volume = buildGeometry(request, smallest_extent);
    // Coarser than half the thinnest extent, Gmsh may fail to fill the volume: a tiny target
    // gives more tetrahedra than asked for instead.
    const double coarsest = 0.5 * smallest_extent;
    gmsh::option::setNumber("Mesh.MeshSizeFromPoints", 0);
    gmsh::option::setNumber("Mesh.MeshSizeFromCurvature", 0);
    gmsh::option::setNumber("Mesh.MeshSizeExtendFromBoundary", 0);
    gmsh::option::setNumber("Mesh.Algorithm3D", 1);  // Delaunay
    gmsh::option::setNumber("Mesh.Optimize", 1);
    // Delaunay meshes come close to regular tetrahedra.
    GeneratedMesh result =
        meshToTargetCount(regularTetrahedronEdge(volume, request.target_elements), coarsest,
                          request.target_elements, [] { gmsh::model::mesh::clear(); });
    if (request.shape == Shape::kOrgan) {
      // Warp the meshed ellipsoid, then let Gmsh's tetrahedral optimizer (swaps and interior
      // relocation) recover the quality the warp took.
      std::vector<std::size_t> tags;
      std::vector<double> coords, parametric;
      gmsh::model::mesh::getNodes(tags, coords, parametric, -1, -1, false, false);
      for (std::size_t i = 0; i < tags.size(); ++i) {
        const Vec3 p =
            warpOrgan({coords[3 * i], coords[3 * i + 1], coords[3 * i + 2]}, request.organ);
        gmsh::model::mesh::setNode(tags[i], {p[0], p[1], p[2]}, {});
      }
      gmsh::model::mesh::optimize("", false, 1);
    }
    result.mesh = extractTetMesh();
    return result;
  });
}

}  // namespace haystack::tools::mesh
