#pragma once

#include <cstddef>
#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

#include "tools/mesh/tet_mesh.h"

namespace haystack::tools::mesh {

/// Prints a generated volume mesh's size and element quality on one line of `log` (as
/// `haystack phantom` and `haystack scene build` report them) and returns the figures as JSON
/// (tetrahedra, nodes, target, radius ratios, dihedral angles, volume in m³). Sets `problem` (else
/// empties it) when the mesh has inverted or flat tetrahedra or its boundary is not closed.
nlohmann::json describeVolumeMesh(const std::string& name, const TetMesh& mesh, std::size_t target,
                                  std::ostream& log, std::string& problem);

}  // namespace haystack::tools::mesh
