// `haystack mesh`: tetrahedral meshes for scenes (box, liver-like organ, abdominal-wall slab),
// and the ribs' surface (triangles), written as Gmsh MSH 2.2 ASCII in metres.

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "tools/haystack/commands.h"
#include "tools/mesh/mesh_generator.h"
#include "tools/mesh/rib_mesh.h"
#include "tools/mesh/tet_mesh.h"

namespace haystack::tools {

namespace {

struct MeshCommand : Command {
  CLI::App* box = nullptr;
  CLI::App* organ = nullptr;
  CLI::App* slab = nullptr;
  CLI::App* ribs = nullptr;
  mesh::RibRequest rib_request;
  double rib_length = 2 * mesh::RibRequest{}.half_length;  // m
  std::vector<double> size;                                // m, box only
  long long elements = 0;
  std::string out_file;
  std::string surface_file;

  int run() override {
    mesh::MeshRequest request;
    std::string shape_name;
    const std::vector<std::string> extra = app->remaining(true);
    if (!box->parsed() && !organ->parsed() && !slab->parsed() && !ribs->parsed()) {
      std::cerr << "haystack mesh: error: expected a shape: box, organ, slab or ribs";
      if (!extra.empty()) std::cerr << ", got \"" << extra.front() << "\"";
      std::cerr << "\nRun `haystack mesh --help` for more information.\n";
      return 2;
    }
    if (!extra.empty()) {
      std::cerr << "haystack mesh: error: unexpected argument \"" << extra.front() << "\"\n";
      return 2;
    }
    if (ribs->parsed()) return runRibs();
    if (box->parsed()) {
      request.shape = mesh::Shape::kBox;
      shape_name = "box";
      if (size.size() != 3) return usage("box", "--size expects LX,LY,LZ (three lengths in m)");
      for (double s : size)
        if (!(s > 0)) return usage("box", "--size: every length must be > 0 m");
      request.box_size = {size[0], size[1], size[2]};
    } else if (organ->parsed()) {
      request.shape = mesh::Shape::kOrgan;
      shape_name = "organ";
    } else {
      request.shape = mesh::Shape::kSlab;
      shape_name = "slab";
    }
    if (elements <= 0 || elements > 50'000'000)
      return usage(shape_name,
                   "--elements must be a count in [1, 50000000], got " + std::to_string(elements));
    request.target_elements = static_cast<std::size_t>(elements);

    // Before meshing, which takes a while: the output folders must exist.
    for (const auto& [option, file] : {std::pair{"--out", out_file}, {"--surface", surface_file}}) {
      if (file.empty()) continue;
      const auto folder = std::filesystem::path(file).parent_path();
      if (!folder.empty() && !std::filesystem::is_directory(folder)) {
        std::cerr << "haystack mesh " << shape_name << ": error: " << option << ": cannot write \""
                  << file << "\": no folder \"" << folder.string() << "\"\n";
        return 1;
      }
    }
    mesh::GeneratedMesh generated;
    try {
      generated = mesh::generateMesh(request);
    } catch (const mesh::MeshGenerationError& e) {
      std::cerr << "haystack mesh " << shape_name << ": error: " << e.what() << "\n";
      return 1;
    }
    const mesh::TetMesh& m = generated.mesh;
    const mesh::MeshQuality q = mesh::computeQuality(m);
    const auto boundary = mesh::boundaryTriangles(m);
    const std::size_t open_edges = mesh::openEdgeCount(boundary);

    std::printf("haystack mesh %s: %s\n", shape_name.c_str(), out_file.c_str());
    std::printf("  nodes        %zu\n", m.points.size());
    std::printf("  tetrahedra   %zu (target %lld, %+.1f%%; mesh size %.2f mm, %d passes)\n",
                m.tets.size(), elements, 100.0 * (double(m.tets.size()) / elements - 1),
                generated.mesh_size * 1e3, generated.passes);
    std::printf("  boundary     %zu triangles, %s\n", boundary.size(),
                open_edges == 0 ? "closed" : (std::to_string(open_edges) + " open edges").c_str());
    std::printf("  extent       %.2f x %.2f x %.2f cm, volume %.4g L (%.4g m^3)\n",
                (q.max[0] - q.min[0]) * 1e2, (q.max[1] - q.min[1]) * 1e2,
                (q.max[2] - q.min[2]) * 1e2, q.volume * 1e3, q.volume);
    std::printf(
        "  quality      radius ratio min %.3f mean %.3f; dihedral angles %.2f to %.2f deg\n",
        q.min_radius_ratio, q.mean_radius_ratio, q.min_dihedral_deg, q.max_dihedral_deg);
    std::printf("  inverted     %zu\n", q.inverted);
    const double deviation = double(m.tets.size()) / elements - 1;
    if (deviation > 0.2 || deviation < -0.2)
      std::cerr << "haystack mesh " << shape_name << ": note: " << m.tets.size()
                << " tetrahedra, not about " << elements
                << (deviation > 0 ? " (the coarsest mesh this shape allows)\n" : "\n");
    if (q.inverted > 0) {
      std::cerr << "haystack mesh " << shape_name << ": error: " << q.inverted
                << " inverted or flat tetrahedra; no file written\n";
      return 1;
    }
    if (open_edges > 0) {
      std::cerr << "haystack mesh " << shape_name
                << ": error: the boundary is not closed; no file written\n";
      return 1;
    }
    std::string error;
    if (!mesh::writeVolumeMsh(out_file, m, error)) {
      std::cerr << "haystack mesh " << shape_name << ": error: --out: " << error << "\n";
      return 1;
    }
    if (!surface_file.empty()) {
      if (!mesh::writeSurfaceMsh(surface_file, m, boundary, error)) {
        std::cerr << "haystack mesh " << shape_name << ": error: --surface: " << error << "\n";
        return 1;
      }
      std::printf("  surface      %s\n", surface_file.c_str());
    }
    return 0;
  }

  /// `haystack mesh ribs`: a closed triangulated surface, no tetrahedra.
  int runRibs() {
    rib_request.half_length = rib_length / 2;
    mesh::SurfaceMesh ribs_mesh;
    try {
      ribs_mesh = mesh::generateRibs(rib_request);
    } catch (const mesh::RibError& e) {
      return usage("ribs", e.what());
    }
    const std::size_t open_edges = mesh::openEdgeCount(ribs_mesh.triangles);
    Vec3 lo = ribs_mesh.points.front(), hi = lo;
    for (const auto& p : ribs_mesh.points)
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
    // Enclosed volume by the divergence theorem: positive when the normals point outwards.
    double volume = 0;
    for (const auto& t : ribs_mesh.triangles) {
      const auto &a = ribs_mesh.points[t[0]], &b = ribs_mesh.points[t[1]],
                 &c = ribs_mesh.points[t[2]];
      volume += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                 a[2] * (b[0] * c[1] - b[1] * c[0])) /
                6;
    }
    std::printf("haystack mesh ribs: %s\n", out_file.c_str());
    std::printf("  ribs         %d, %.1f mm thick, %.1f mm apart, %.1f cm long\n",
                rib_request.count, rib_request.radius * 2e3, rib_request.spacing * 1e3,
                rib_length * 1e2);
    std::printf("  nodes        %zu\n", ribs_mesh.points.size());
    std::printf("  triangles    %zu, %s\n", ribs_mesh.triangles.size(),
                open_edges == 0 ? "closed" : (std::to_string(open_edges) + " open edges").c_str());
    std::printf("  extent       x %.2f to %.2f, y %.2f to %.2f, z %.2f to %.2f cm\n", lo[0] * 1e2,
                hi[0] * 1e2, lo[1] * 1e2, hi[1] * 1e2, lo[2] * 1e2, hi[2] * 1e2);
    std::printf("  volume       %.4g cm^3 (outward normals: > 0)\n", volume * 1e6);
    if (open_edges > 0 || !(volume > 0)) {
      std::cerr << "haystack mesh ribs: error: the surface is not closed and outward; no file "
                   "written\n";
      return 1;
    }
    const auto folder = std::filesystem::path(out_file).parent_path();
    if (!folder.empty() && !std::filesystem::is_directory(folder)) {
      std::cerr << "haystack mesh ribs: error: --out: cannot write \"" << out_file
                << "\": no folder \"" << folder.string() << "\"\n";
      return 1;
    }
    std::string error;
    if (!mesh::writeSurfaceMsh(out_file, mesh::TetMesh{ribs_mesh.points, {}}, ribs_mesh.triangles,
                               error)) {
      std::cerr << "haystack mesh ribs: error: --out: " << error << "\n";
      return 1;
    }
    return 0;
  }

  static int usage(const std::string& shape, const std::string& message) {
    std::cerr << "haystack mesh " << shape << ": error: " << message << "\n";
    return 2;
  }
};

CLI::App* addShape(CLI::App& parent, MeshCommand& command, const std::string& name,
                   const std::string& help) {
  auto* sub = parent.add_subcommand(name, help);
  sub->add_option("--elements,-n", command.elements, "number of tetrahedra wanted (about)")
      ->required();
  sub->add_option("--out,-o", command.out_file, "volume mesh to write (Gmsh MSH 2.2 ASCII, m)")
      ->required();
  sub->add_option("--surface", command.surface_file,
                  "also write the boundary surface (outward triangles) as MSH 2.2 ASCII");
  return sub;
}

}  // namespace

std::unique_ptr<Command> addMeshCommand(CLI::App& app) {
  auto command = std::make_unique<MeshCommand>();
  auto* sub = app.add_subcommand(
      "mesh", "Generate a tetrahedral mesh (Gmsh) and print its size and element quality");
  command->app = sub;
  // The shape is checked in run(), to name a wrong one; so are stray arguments.
  sub->require_subcommand(0, 1);
  sub->allow_extras();
  command->box = addShape(*sub, *command, "box", "a box [0,LX]x[0,LY]x[0,LZ]");
  command->box->add_option("--size", command->size, "LX,LY,LZ in m, e.g. 0.1,0.01,0.01")
      ->required()
      ->delimiter(',')
      ->expected(3);
  command->organ = addShape(*sub, *command, "organ",
                            "a liver-like organ, about 20 x 15 x 10 cm, centred at the origin");
  command->slab = addShape(*sub, *command, "slab",
                           "an abdominal-wall-like curved slab, 30 x 20 cm, 2.5 cm thick");
  // Ribs: a surface, not a tetrahedral mesh (no --elements, no --surface).
  auto& r = command->rib_request;
  auto* ribs = sub->add_subcommand(
      "ribs",
      "ribs inside the slab's +y side: closed tubes along x, curving down at their ends "
      "(triangles, for a NeedleInsertionController's obstacles)");
  command->ribs = ribs;
  ribs->add_option("--out,-o", command->out_file, "surface to write (Gmsh MSH 2.2 ASCII, m)")
      ->required();
  ribs->add_option("--count", r.count, "number of ribs")->capture_default_str();
  ribs->add_option("--radius", r.radius, "radius of a rib's section, m")->capture_default_str();
  ribs->add_option("--spacing", r.spacing, "between neighbouring ribs along the wall's arc, m")
      ->capture_default_str();
  ribs->add_option("--first-y", r.first_y, "y of the lowest rib's middle, m")
      ->capture_default_str();
  ribs->add_option("--length", command->rib_length, "length along x, centred on x = 0, m")
      ->capture_default_str();
  ribs->add_option("--droop", r.droop, "how far the ribs' ends are below their middle, m")
      ->capture_default_str();
  ribs->add_option("--around", r.around, "vertices around a section")->capture_default_str();
  ribs->add_option("--step", r.step, "distance between sections along a rib, m")
      ->capture_default_str();
  return command;
}

}  // namespace haystack::tools
