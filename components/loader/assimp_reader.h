#pragma once

#include <string>

#include "components/loader/mesh_data.h"

namespace haystack::components {

/// What readWithAssimp() does with faces that have a repeated vertex and triangles of zero area.
enum class DegenerateFaces {
  kReject,  // errors (the scene loaders)
  kKeep,    // kept as they are, for a caller that repairs them (`haystack scene build`)
};

/// Reads a surface mesh through assimp: the line segments, triangles and quads of every mesh of the
/// file, in assimp's order. Vertices are welded by exact position and numbered in the order the
/// faces first use them (assimp does not keep the file's vertex order; unused vertices are
/// dropped). Coordinates come through assimp's single precision.
/// Faces of more than 4 vertices and files without any face or segment are errors, and so are
/// degenerate faces unless `degenerate` is kKeep, and so are faces naming a vertex their mesh does
/// not have (checked before assimp's post-processing) and PLY files that assimp 5.2 mishandles
/// (checkPlyForAssimp). On failure returns false with a phrase naming `path`.
bool readWithAssimp(const std::string& path, unsigned int post_processing, MeshData& out,
                    std::string& error, DegenerateFaces degenerate = DegenerateFaces::kReject);

}  // namespace haystack::components
