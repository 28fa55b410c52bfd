#pragma once

#include <string>

#include "components/loader/mesh_data.h"

namespace haystack::components {

/// How readObjFile() builds the mesh (SOFA's MeshOBJLoader options).
struct ObjReadOptions {
  /// Split a vertex used with several (texture coordinate, normal) pairs into one vertex per pair
  /// (SOFA's handleSeams); unused vertices are then dropped.
  bool handle_seams = false;
  /// Faces of 4 vertices become two triangles (0 1 2, 0 2 3) instead of a quad.
  bool triangulate = false;
};

/// Reads a Wavefront OBJ file as SOFA's MeshOBJLoader does: vertices (`v`) in the file's order
/// and all of them (without handleSeams), faces (`f`) of 3 vertices as triangles, of 4 as quads,
/// of more as a fan of triangles (0, j−1, j); `l` lines as segments between consecutive vertices
/// (SOFA makes triangles of an `l` line of more than 2 vertices; the OBJ format means a
/// poly-line); indices 1-based or negative (relative to the vertices read so far), `v/vt/vn`,
/// `v//vn`, `v/vt` forms. Materials, groups, smoothing and free-form entries are skipped.
/// Coordinates are read in double precision. Errors (false, `error` = `path:line: ...`): a
/// malformed number, an index of 0 or outside the vertices defined so far, a face with a
/// repeated vertex, a face of fewer than 3 vertices, a file without vertices.
bool readObjFile(const std::string& path, const ObjReadOptions& options, MeshData& out,
                 std::string& error);

}  // namespace haystack::components
