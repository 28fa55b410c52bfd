// `haystack bench fem`: time per implicit step of tetrahedral FEM bodies, split into phases,
// for the shipped organ and wall meshes and over a range of mesh sizes.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "components/register_components.h"
#include "framework/base_mechanical_state.h"
#include "framework/scene_loader.h"
#include "tools/haystack/commands.h"

namespace haystack::tools {

namespace {

using Clock = std::chrono::steady_clock;

/// One solver configuration of the benchmark.
struct SolverSetup {
  const char* name;
  const char* xml;
};

const SolverSetup kSolvers[] = {
    {"SparseLDL every step", "<SparseLDLSolver name=\"solver\"/>"},
    {"PCG, factor every 10 steps",
     "<PCGLinearSolver name=\"solver\" iterations=\"200\" tolerance=\"1e-6\" update_step=\"10\" "
     "preconditioner=\"@ldl\"/><SparseLDLSolver name=\"ldl\"/>"},
};

/// A structured box of nx x ny x nz cubes, 6 tetrahedra each, as MeshTopology attributes.
struct Box {
  std::string positions, tetrahedra, fixed;
  std::size_t count = 0;
};

Box makeBox(int nx, int ny, int nz, double size) {
  Box box;
  std::ostringstream p, t, f;
  p.precision(10);
  auto id = [&](int i, int j, int k) { return (i * (ny + 1) + j) * (nz + 1) + k; };
  for (int i = 0; i <= nx; ++i)
    for (int j = 0; j <= ny; ++j)
      for (int k = 0; k <= nz; ++k) {
        p << size * i << ' ' << size * j << ' ' << size * k << ' ';
        if (i == 0) f << id(i, j, k) << ' ';
      }
  static const int kKuhn[6][4] = {{0, 1, 3, 7}, {0, 3, 2, 7}, {0, 2, 6, 7},
                                  {0, 6, 4, 7}, {0, 4, 5, 7}, {0, 5, 1, 7}};
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) {
        int c[8];
        for (int n = 0; n < 8; ++n) c[n] = id(i + (n >> 2 & 1), j + (n >> 1 & 1), k + (n & 1));
        for (const auto& tet : kKuhn) {
          // Orientation does not matter to the element (it uses |V|).
          t << c[tet[0]] << ' ' << c[tet[1]] << ' ' << c[tet[2]] << ' ' << c[tet[3]] << ' ';
          ++box.count;
        }
      }
  box.positions = p.str();
  box.tetrahedra = t.str();
  box.fixed = f.str();
  return box;
}

std::string bodyScene(const std::string& topology_xml, const std::string& fixed_xml,
                      const char* method, double young, const char* solver) {
  std::ostringstream xml;
  xml << "<Node name=\"root\" dt=\"0.01\" gravity=\"0 -9.81 0\"><Node name=\"body\">"
      << "<EulerImplicitSolver rayleighMass=\"0.1\" rayleighStiffness=\"0.1\"/>" << solver
      << topology_xml << "<MechanicalObject name=\"dofs\"/>"
      << "<MeshMatrixMass massDensity=\"1000\" lumping=\"1\"/>" << fixed_xml
      << "<TetrahedronFEMForceField method=\"" << method << "\" youngModulus=\"" << young
      << "\" poissonRatio=\"0.45\"/></Node></Node>";
  return xml.str();
}

struct Result {
  double ms_per_step = 0;
  std::map<std::string, TimingStats::Entry> phases;
  std::size_t dofs = 0;
};

Result runSteps(const std::string& xml, int steps) {
  auto scene = instantiateScene(parseSceneText(xml, "bench"), components::defaultFactory());
  scene->step();  // first step: symbolic analysis, allocations
  scene->timing().clear();
  const auto start = Clock::now();
  scene->step(steps);
  Result r;
  r.ms_per_step = std::chrono::duration<double, std::milli>(Clock::now() - start).count() / steps;
  r.phases = scene->timing().entries();
  scene->root().forEachComponent([&](Component& c) {
    if (auto* s = dynamic_cast<BaseMechanicalState*>(&c)) r.dofs += s->numDofs();
  });
  return r;
}

void printPhases(const Result& r, int steps) {
  for (const auto& [phase, entry] : r.phases)
    std::printf("      %-36s %9.3f ms/step  (%ld calls)\n", phase.c_str(),
                entry.seconds * 1e3 / steps, entry.calls);
}

struct BenchCommand : Command {
  int steps = 20;
  std::string mesh_dir = HAYSTACK_SOURCE_DIR "/scenes/meshes";
  std::vector<int> sizes{2000, 5000, 10000, 20000, 50000, 100000};
  bool table = true;

  int run() override {
    std::printf("haystack bench fem: %d implicit steps of 0.01 s after one warm-up step\n", steps);
    struct Mesh {
      const char* label;
      const char* file;
      const char* method;
      double young;
      double fixed_below_x;  // m: nodes with x below this are fixed
    };
    const Mesh meshes[] = {
        {"liver (corotational, E = 1 kPa)", "liver.msh", "large", 1000, -0.085},
        {"abdominal wall (linear, E = 5 kPa)", "abdominal_wall.msh", "small", 5000, -0.10},
    };
    for (const auto& m : meshes) {
      const std::string path = mesh_dir + "/" + m.file;
      if (!std::filesystem::exists(path)) {
        std::fprintf(stderr, "haystack bench: error: %s not found (--mesh-dir)\n", path.c_str());
        return 1;
      }
      const std::string topology =
          "<MeshGmshLoader name=\"loader\" filename=\"" + path +
          "\"/><TetrahedronSetTopologyContainer name=\"topology\" src=\"@loader\"/>";
      // Fixed nodes from a box, so the benchmark needs no engine: found once from the mesh.
      const std::string fixed = fixedNodes(topology, m.fixed_below_x);
      std::printf("\n  %s: %s\n", m.label, path.c_str());
      for (const auto& s : kSolvers) {
        try {
          const Result r = runSteps(bodyScene(topology, fixed, m.method, m.young, s.xml), steps);
          std::printf("    %-28s %9.2f ms/step  (%zu DoFs)\n", s.name, r.ms_per_step, r.dofs);
          printPhases(r, steps);
        } catch (const InputError& e) {
          std::fprintf(stderr, "%s", e.what());
          return 1;
        }
      }
    }
    if (table) printScalingTable();
    return 0;
  }

  std::string fixedNodes(const std::string& topology, double below_x) {
    auto scene = instantiateScene(parseSceneText("<Node name=\"root\">" + topology +
                                                     "<MechanicalObject name=\"dofs\"/></Node>",
                                                 "bench"),
                                  components::defaultFactory());
    auto* dofs = dynamic_cast<BaseMechanicalState*>(scene->root().findComponent("dofs"));
    std::ostringstream indices;
    const auto points = dofs->points();
    for (std::size_t i = 0; i < points.size(); ++i)
      if (points[i].x() < below_x) indices << i << ' ';
    return "<FixedConstraint indices=\"" + indices.str() + "\"/>";
  }

  void printScalingTable() {
    std::printf("\n  corotational boxes (E = 1 kPa, one face fixed), ms per step\n");
    std::printf("    %10s %8s", "tetrahedra", "DoFs");
    for (const auto& s : kSolvers) std::printf(" %28s", s.name);
    std::printf("\n");
    std::vector<std::vector<double>> times(std::size(kSolvers));
    std::vector<double> counts;
    for (int target : sizes) {
      // An elongated box, 2:1:1 cubes, with about `target` tetrahedra.
      const int n = std::max(1, static_cast<int>(std::round(std::cbrt(target / 12.0))));
      const Box box = makeBox(2 * n, n, n, 0.2 / (2 * n));
      const std::string topology = "<MeshTopology name=\"topology\" position=\"" + box.positions +
                                   "\" tetrahedra=\"" + box.tetrahedra + "\"/>";
      const std::string fixed = "<FixedConstraint indices=\"" + box.fixed + "\"/>";
      counts.push_back(static_cast<double>(box.count));
      std::printf("    %10zu %8d", box.count, 3 * (2 * n + 1) * (n + 1) * (n + 1));
      for (std::size_t s = 0; s < std::size(kSolvers); ++s) {
        const Result r = runSteps(bodyScene(topology, fixed, "large", 1000, kSolvers[s].xml),
                                  std::max(3, steps / 4));
        times[s].push_back(r.ms_per_step);
        std::printf(" %28.2f", r.ms_per_step);
      }
      std::printf("\n");
      std::fflush(stdout);
    }
    std::printf("    %19s", "growth exponent");
    for (std::size_t s = 0; s < std::size(kSolvers); ++s) {
      // Least-squares slope of log(time) against log(size).
      double mx = 0, my = 0;
      for (std::size_t i = 0; i < counts.size(); ++i) {
        mx += std::log(counts[i]);
        my += std::log(times[s][i]);
      }
      mx /= counts.size();
      my /= counts.size();
      double sxy = 0, sxx = 0;
      for (std::size_t i = 0; i < counts.size(); ++i) {
        sxy += (std::log(counts[i]) - mx) * (std::log(times[s][i]) - my);
        sxx += (std::log(counts[i]) - mx) * (std::log(counts[i]) - mx);
      }
      std::printf(" %28.2f", sxx > 0 ? sxy / sxx : 0.0);
    }
    std::printf("\n");
  }
};

}  // namespace

std::unique_ptr<Command> addBenchCommand(CLI::App& app) {
  auto command = std::make_unique<BenchCommand>();
  auto* sub = app.add_subcommand("bench", "Benchmarks (figures printed, with a breakdown)");
  command->app = sub;
  auto* fem = sub->add_subcommand("fem", "Time per implicit step of tetrahedral FEM bodies");
  sub->require_subcommand(1);
  fem->add_option("--steps", command->steps, "steps timed per case")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  fem->add_option("--mesh-dir", command->mesh_dir, "folder with liver.msh and abdominal_wall.msh")
      ->capture_default_str();
  fem->add_option("--sizes", command->sizes, "tetrahedron counts of the scaling table")
      ->delimiter(',');
  fem->add_flag("!--no-table", command->table, "skip the scaling table");
  return command;
}

}  // namespace haystack::tools
