#pragma once

#include <stdexcept>
#include <string>

#include "tools/mesh/surface_mesh.h"

namespace haystack::tools::mesh {

/// A surface file that cannot be read or written. what() starts with the path as given:
/// `liver.stl: the file has no triangles or quads`.
struct SurfaceFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Reads the triangles of a surface file, then its quads split in two along their 0-2 diagonal
/// (so triangle numbers follow the file's only when it has no quads), by the extension
/// (case-insensitive): .obj .stl .ply through assimp (single precision; vertices at exactly the
/// same position are joined, unused ones dropped), .vtk .vtu .vtp through the project's VTK readers
/// and .msh (MSH 1, 2.x, 4.1 ASCII) through its Gmsh reader (double precision, every point of the
/// file kept, in the file's order). Line segments, points and tetrahedra of the file are ignored.
/// Coordinates are multiplied by `metres_per_unit` (1e-3 when the file is in millimetres; > 0).
/// Nothing is repaired: triangles with a repeated vertex or of zero area and vertices at nearly
/// the same position come through as they are in the file (see repairSurface()).
/// Throws SurfaceFileError when the file is missing, unreadable, of an unknown extension, not
/// valid in its format or without any triangle or quad.
SurfaceMesh readSurfaceFile(const std::string& path, double metres_per_unit);

/// Writes `surface` by the extension of `path`: .stl (binary, single precision), .obj, .ply
/// (ASCII, double), .vtk (legacy ASCII POLYDATA) or .msh (MSH 2.2 ASCII, physical and elementary
/// tag 1); ASCII coordinates with 17 significant digits. Coordinates are divided by
/// `metres_per_unit` (> 0). Throws SurfaceFileError when the file cannot be written or the
/// extension is not one of these.
void writeSurfaceFile(const std::string& path, const SurfaceMesh& surface, double metres_per_unit);

}  // namespace haystack::tools::mesh
