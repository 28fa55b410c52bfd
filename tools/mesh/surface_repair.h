#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "tools/mesh/surface_mesh.h"

namespace haystack::tools::mesh {

/// What a surface must become.
enum class SurfaceKind {
  /// A surface meshed into tetrahedra or tested for inside (the liver, the tumour): closed and
  /// manifold, normals outward. Several closed pieces are allowed.
  kClosed,
  /// A skin: may stay open where the CT volume was cut (boundary loops larger than a small hole).
  kOpenSkin,
  /// A surface the scene uses as it is, never meshed into tetrahedra: a vessel tree (mapped to
  /// the liver) or a bone or organ (an obstacle to the needle). Only the clean-up of the first
  /// steps (unused and duplicate vertices, repeated-vertex, zero-area and duplicate triangles):
  /// its pieces may overlap and touch (a tree of overlapping tubes), be open or mixed in
  /// orientation, and small pieces are kept (a vessel's thin branch).
  kGeometryOnly,
};

/// A defect that repairSurface() does not repair. what() names the problem and where it is, in
/// metres (`3 edges are shared by more than two triangles (non-manifold), first at (0.012,
/// -0.034, 0.101) m`); the caller prefixes the file name.
struct SurfaceDefect : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct RepairOptions {
  /// m, >= 0: vertices closer than this are one vertex; a triangle whose height (twice its area
  /// over its longest edge) is at most this has zero area.
  double weld_tolerance = 1e-6;
  /// A boundary loop whose perimeter is below this fraction of the bounding-box diagonal is a
  /// small hole, filled; a larger one is a defect (kClosed) or a cut of the CT volume (kOpenSkin).
  double max_hole_fraction = 0.05;
  /// Connected pieces (sharing no vertex with each other) with fewer than this fraction of the
  /// triangles are segmentation islands, dropped; the largest piece is always kept.
  double max_fragment_fraction = 0.01;
};

struct RepairedSurface {
  /// Consistently oriented; every connected piece enclosing a positive volume (outward normals).
  /// kOpenSkin: the volume of a piece with its open loops capped. Points that no triangle uses are
  /// dropped; points and triangles otherwise keep their order, points added to fill holes and
  /// triangles that fill them or replace a zero-area one come last.
  SurfaceMesh surface;
  /// One phrase per kind of repair made, with counts, in the order they were made: "welded 1,204
  /// duplicate vertices", "filled 2 holes of 5 and 9 edges". Empty when the input was clean, and
  /// then `surface` is the input, unchanged.
  std::vector<std::string> repairs;
  std::size_t boundary_loops = 0;  // loops left open (kOpenSkin only; 0 for kClosed)
  double enclosed_volume = 0;      // m³, > 0 (kClosed only; 0 for kOpenSkin)
};

/// Checks `in` and makes the standard repairs, each reported, in this order: drops unused
/// vertices; joins vertices within weld_tolerance; drops triangles with a repeated vertex; removes
/// zero-area triangles, splitting the neighbour across the long edge at the middle vertex so that
/// no crack is left; drops duplicate triangles (the same three vertices in any order). Then, but
/// for kGeometryOnly: drops fins (a triangle on an edge of more than two, free on its other
/// edges); splits what is not manifold, as segmentations leave it where two parts of the body
/// touch (an edge of more than two triangles: its triangles paired into sheets by angle about
/// the edge, each pair enclosing material; a vertex where separate fans of triangles meet,
/// bow-tie: a copy of it per fan, each copy moved a tenth of an edge towards its fan's centre so
/// that the sheets come apart); drops pieces under max_fragment_fraction (every piece above it
/// is kept, for vessel trees and bones); makes the orientation consistent, flipping the fewest
/// triangles; fills small holes with a fan around the loop's centroid (one triangle for a loop
/// of 3 edges); turns inside-out pieces outward.
/// Throws SurfaceDefect for what it does not repair: an index out of range or a non-finite
/// coordinate (any kind); for kClosed and kOpenSkin also a non-orientable piece (Möbius-like); a
/// hole too large to fill (kClosed); triangles that cross (self-intersection: neighbours sharing
/// an edge are not tested, those sharing a vertex only away from it, and coplanar overlaps are
/// not detected); no triangle left. Slivers of non-zero area and handles (small tunnels) are
/// kept as they are.
RepairedSurface repairSurface(const SurfaceMesh& in, SurfaceKind kind,
                              const RepairOptions& options = {});

}  // namespace haystack::tools::mesh
