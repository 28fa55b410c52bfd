#include "tools/mesh/mesh_report.h"

#include <cstdio>

namespace haystack::tools::mesh {

namespace {
std::string fixed(const char* pattern, double v) {
  char text[64];
  std::snprintf(text, sizeof text, pattern, v);
  return text;
}
}  // namespace

nlohmann::json describeVolumeMesh(const std::string& name, const TetMesh& mesh, std::size_t target,
                                  std::ostream& log, std::string& problem) {
  const MeshQuality q = computeQuality(mesh);
  const std::size_t open = openEdgeCount(boundaryTriangles(mesh));
  log << "  " << name << ": " << mesh.tets.size() << " tetrahedra (target " << target << "), "
      << mesh.points.size() << " nodes; radius ratio min " << fixed("%.3f", q.min_radius_ratio)
      << " mean " << fixed("%.3f", q.mean_radius_ratio) << "; dihedral angles "
      << fixed("%.2f", q.min_dihedral_deg) << " to " << fixed("%.2f", q.max_dihedral_deg)
      << " deg; " << q.inverted << " inverted\n";
  problem.clear();
  if (q.inverted > 0)
    problem = name + ": inverted or flat tetrahedra";
  else if (open > 0)
    problem = name + ": the boundary is not closed";
  return {{"tetrahedra", mesh.tets.size()},
          {"nodes", mesh.points.size()},
          {"target", target},
          {"min_radius_ratio", q.min_radius_ratio},
          {"mean_radius_ratio", q.mean_radius_ratio},
          {"min_dihedral_deg", q.min_dihedral_deg},
          {"max_dihedral_deg", q.max_dihedral_deg},
          {"volume_m3", q.volume}};
}

}  // namespace haystack::tools::mesh
