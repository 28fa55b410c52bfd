#include "tools/mesh/gmsh_session.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <unordered_map>
#include <vector>

#include <gmsh.h>

namespace haystack::tools::mesh {

GmshSession::GmshSession() {
  gmsh::initialize(0, nullptr, false);
  gmsh::option::setNumber("General.Terminal", 0);
  gmsh::option::setNumber("General.Verbosity", 1);  // errors only: the log gets nothing at 0
  gmsh::option::setNumber("General.NumThreads", 1);
  gmsh::option::setNumber("Mesh.MaxNumThreads3D", 1);
  gmsh::option::setNumber("General.AbortOnError", 0);
  gmsh::logger::start();
  gmsh::model::add("haystack");
}

GmshSession::~GmshSession() {
  gmsh::logger::stop();
  gmsh::finalize();
}

namespace {

/// The first error Gmsh logged since the last call ("" if none); empties the log.
std::string firstLoggedError() {
  std::vector<std::string> log;
  gmsh::logger::get(log);
  gmsh::logger::stop();
  gmsh::logger::start();
  for (const std::string& line : log)
    if (line.rfind("Error", 0) == 0) return line;
  return "";
}

}  // namespace

double regularTetrahedronEdge(double volume, std::size_t count) {
  // A regular tetrahedron of edge h has volume h³ / (6√2).
  return std::cbrt(volume * 6 * std::numbers::sqrt2 / static_cast<double>(count));
}

std::size_t meshAtSize(double h, const std::function<void()>& prepare) {
  prepare();
  firstLoggedError();
  gmsh::option::setNumber("Mesh.MeshSizeMin", 0.5 * h);
  gmsh::option::setNumber("Mesh.MeshSizeMax", h);
  gmsh::model::mesh::generate(3);
  if (const std::string error = firstLoggedError(); !error.empty())
    throw MeshGenerationError("Gmsh: " + error);
  std::vector<std::size_t> tags, nodes;
  gmsh::model::mesh::getElementsByType(4, tags, nodes);
  if (tags.empty()) throw MeshGenerationError("Gmsh made no tetrahedra");
  return tags.size();
}

GeneratedMesh meshToTargetCount(double first_size, double coarsest, std::size_t target_elements,
                                const std::function<void()>& prepare) {
  const double target = static_cast<double>(target_elements);
  double h = std::min(coarsest, first_size);
  GeneratedMesh result;
  for (int pass = 1; pass <= 5; ++pass) {
    const std::size_t count = meshAtSize(h, prepare);
    result.mesh_size = h;
    result.passes = pass;
    const double ratio = static_cast<double>(count) / target;
    if (std::abs(ratio - 1) <= 0.03 || pass == 5) break;
    const double next = std::min(coarsest, h * std::cbrt(ratio));
    if (next == h) break;
    h = next;
  }
  return result;
}

TetMesh extractTetMesh() {
  std::vector<std::size_t> element_tags, element_nodes;
  gmsh::model::mesh::getElementsByType(4, element_tags, element_nodes);
  std::vector<std::size_t> node_tags;
  std::vector<double> coords, parametric;
  gmsh::model::mesh::getNodes(node_tags, coords, parametric, -1, -1, false, false);
  std::vector<std::size_t> order(node_tags.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return node_tags[a] < node_tags[b]; });
  std::unordered_map<std::size_t, std::size_t> used;  // Gmsh tag → our index
  for (std::size_t tag : element_nodes) used.emplace(tag, 0);
  TetMesh mesh;
  for (std::size_t i : order) {
    auto it = used.find(node_tags[i]);
    if (it == used.end()) continue;
    it->second = mesh.points.size();
    mesh.points.push_back({coords[3 * i], coords[3 * i + 1], coords[3 * i + 2]});
  }
  mesh.tets.reserve(element_tags.size());
  for (std::size_t e = 0; e < element_tags.size(); ++e) {
    Tet t;
    for (int k = 0; k < 4; ++k) t[k] = used.at(element_nodes[4 * e + k]);
    mesh.tets.push_back(t);
  }
  return mesh;
}

}  // namespace haystack::tools::mesh
