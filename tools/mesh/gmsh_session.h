#pragma once

// What the Gmsh-based meshers share (internal to tools/mesh/): one session, the size iteration
// that approaches a tetrahedron count, the extraction of the tetrahedra, Gmsh's errors as
// MeshGenerationError.

#include <cstddef>
#include <exception>
#include <functional>
#include <string>

#include "tools/mesh/mesh_generator.h"
#include "tools/mesh/tet_mesh.h"

namespace haystack::tools::mesh {

/// One Gmsh session: quiet, single-threaded (deterministic), no user configuration files, one
/// empty model, Gmsh's messages logged. Gmsh's errors do not throw (they would from inside its
/// OpenMP regions, which ends the process): meshToTargetCount() checks the log instead. Gmsh is
/// global: one session per process at a time.
class GmshSession {
 public:
  GmshSession();
  ~GmshSession();
  GmshSession(const GmshSession&) = delete;
  GmshSession& operator=(const GmshSession&) = delete;
};

/// The edge length of a regular tetrahedron, m, such that `count` of them fill `volume` (m³):
/// the first guess of a uniform mesh size.
double regularTetrahedronEdge(double volume, std::size_t count);

/// One meshing pass: `prepare` (leaves a model without a mesh: clears the mesh, or rebuilds a
/// model whose geometry is a mesh), then the volumes meshed at the uniform size `h` (m; edges
/// from h / 2 to h). Returns the tetrahedron count. Throws MeshGenerationError with Gmsh's first
/// error, or when it makes no tetrahedra.
std::size_t meshAtSize(double h, const std::function<void()>& prepare);

/// Meshes the current model's volumes (3D) at a uniform size, starting at `first_size` (m) and
/// re-meshing with the size corrected by the cube root of the count's ratio until the
/// tetrahedron count is within 3% of `target` (at most 5 passes); no pass is coarser than
/// `coarsest` (m); each pass is a meshAtSize(). The caller sets the other mesh options. Returns
/// the final size and the passes used (`mesh` left empty: see extractTetMesh()).
GeneratedMesh meshToTargetCount(double first_size, double coarsest, std::size_t target,
                                const std::function<void()>& prepare);

/// The tetrahedra of the current mesh, nodes renumbered densely in Gmsh's tag order.
TetMesh extractTetMesh();

/// Runs `body`, turning what Gmsh throws (std::exception, std::string, anything) into
/// MeshGenerationError prefixed with "Gmsh: "; MeshGenerationError passes through.
template <typename Body>
auto withGmshErrors(Body&& body) -> decltype(body()) {
  try {
    return body();
  } catch (const MeshGenerationError&) {
    throw;
  } catch (const std::exception& e) {
    throw MeshGenerationError(std::string("Gmsh: ") + e.what());
  } catch (const std::string& e) {
    throw MeshGenerationError("Gmsh: " + e);
  } catch (...) {
    throw MeshGenerationError("Gmsh failed");
  }
}

}  // namespace haystack::tools::mesh
