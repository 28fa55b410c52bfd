// `haystack bench fem`: time per implicit step of tetrahedral FEM bodies, split into phases,
// for the shipped organ and wall meshes and over a range of mesh sizes.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "framework/base_mechanical_state.h"
#include "framework/scene_graph_builder.h"
#include "framework/scene_loader.h"
#include "tools/haystack/bench_insertion.h"
#include "tools/haystack/bench_plan.h"
#include "tools/haystack/bench_publish.h"
#include "tools/haystack/commands.h"
#include "tools/mesh/structured_box.h"

namespace haystack::tools {

namespace {

using Clock = std::chrono::steady_clock;

/// One solver configuration of the benchmark: what it adds to the body's node.
struct SolverSetup {
  const char* name;
  void (*add)(SceneNodeBuilder& body);
};

/// A PCG solver named "solver" preconditioned by `preconditioner`, stopping at 1e-3 or 200
/// iterations; refresh_iterations 0: SOFA's default (none).
void addPcg(SceneNodeBuilder& body, int update_step, int refresh_iterations,
            const char* preconditioner) {
  SceneComponentBuilder& pcg = body.add("PCGLinearSolver", "solver");
  pcg.set("iterations", 200).set("tolerance", 1e-3).set("update_step", update_step);
  if (refresh_iterations > 0) pcg.set("refresh_iterations", refresh_iterations);
  pcg.set("preconditioner", preconditioner);
}

const SolverSetup kSolvers[] = {
    {"SparseLDL every step", [](SceneNodeBuilder& body) { body.add("SparseLDLSolver", "solver"); }},
    {"PCG, LDL every 10 steps",
     [](SceneNodeBuilder& body) {
       addPcg(body, 10, 0, "@ldl");
       body.add("SparseLDLSolver", "ldl");
     }},
    {"PCG, warped LDL once",
     [](SceneNodeBuilder& body) {
       addPcg(body, 1000000, 0, "@warp");
       body.add("WarpPreconditioner", "warp");
       body.add("SparseLDLSolver", "ldl");
     }},
    {"PCG, warped LDL if > 10 it.",
     [](SceneNodeBuilder& body) {
       addPcg(body, 1000000, 10, "@warp");
       body.add("WarpPreconditioner", "warp");
       body.add("SparseLDLSolver", "ldl");
     }},
};

/// What puts a body's mesh into its node: a loader and a topology, or a MeshTopology inline.
using AddTopology = std::function<void(SceneNodeBuilder& body)>;

AddTopology meshFile(const std::string& path) {
  return [path](SceneNodeBuilder& body) {
    body.add("MeshGmshLoader", "loader").set("filename", path);
    body.add("TetrahedronSetTopologyContainer", "topology").set("src", "@loader");
  };
}

/// N: the force of the pressed case, chosen so the liver moves by about the 25 mm the paper
/// reports for its tumours.
constexpr double kPressForce = 0.5;

/// What loads a body in a benchmark case.
enum class Load {
  kSag,    // gravity, from rest: the worst case for a reused factorisation
  kPress,  // no gravity, 1.5 N pressed on a patch of the surface: what an insertion does
};

/// The nodes held fixed, and those pressed with `force` (N, shared among them).
struct Regions {
  std::vector<Index> fixed, pressed;
  Vec3 force = Vec3::Zero();
};

SceneDescription bodyScene(const AddTopology& topology, const Regions& regions, Load load,
                           const char* method, double young, const SolverSetup& solver) {
  SceneGraphBuilder scene;
  scene.root()
      .set("dt", 0.01)
      .set("gravity", load == Load::kSag ? Vec3(0, -9.81, 0) : Vec3(0, 0, 0));
  SceneNodeBuilder& body = scene.root().child("body");
  body.add("EulerImplicitSolver").set("rayleighMass", 0.1).set("rayleighStiffness", 0.1);
  solver.add(body);
  topology(body);
  body.add("MechanicalObject", "dofs");
  body.add("MeshMatrixMass").set("massDensity", 1000).set("lumping", true);
  body.add("FixedConstraint").set("indices", regions.fixed);
  if (load == Load::kPress)
    body.add("ConstantForceField").set("indices", regions.pressed).set("totalForce", regions.force);
  body.add("TetrahedronFEMForceField")
      .set("method", method)
      .set("youngModulus", young)
      .set("poissonRatio", 0.45);
  return scene.description("bench");
}

struct Result {
  double ms_per_step = 0;
  std::map<std::string, TimingStats::Entry> phases;
  std::size_t dofs = 0;
  std::vector<Vec3> final_positions;
  double max_displacement = 0;  // m, from the initial positions
};

Result runSteps(const SceneDescription& description, int steps, const Factory& factory) {
  auto scene = instantiateScene(description, factory);
  auto* dofs = dynamic_cast<BaseMechanicalState*>(scene->root().findComponent("body/dofs"));
  const std::vector<Vec3> initial = dofs ? dofs->points() : std::vector<Vec3>{};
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
  if (dofs) {
    r.final_positions = dofs->points();
    for (std::size_t i = 0; i < initial.size(); ++i)
      r.max_displacement = std::max(r.max_displacement, (r.final_positions[i] - initial[i]).norm());
  }
  return r;
}

double maxDistance(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) d = std::max(d, (a[i] - b[i]).norm());
  return d;
}

void printPhases(const Result& r, int steps) {
  for (const auto& [phase, entry] : r.phases)
    std::printf("      %-36s %9.3f ms/step  (%ld calls)\n", phase.c_str(),
                entry.seconds * 1e3 / steps, entry.calls);
  const auto products = r.phases.find("pcg: operator products");
  if (products != r.phases.end())
    std::printf("      %-36s %9.1f per step\n", "PCG iterations",
                static_cast<double>(products->second.calls) / steps);
}

struct BenchCommand : Command {
  int steps = 20;
  std::string mesh_dir = HAYSTACK_SOURCE_DIR "/scenes/meshes";
  std::vector<int> sizes{2000, 5000, 10000, 20000, 50000, 100000};
  bool table = true;
  CLI::App* insertion_app = nullptr;
  InsertionBenchOptions insertion{
      HAYSTACK_SOURCE_DIR "/scenes/insertion/needle_wall_liver.scn", {}, {}, {}};
  CLI::App* plan_app = nullptr;
  PlanBenchOptions plan;
  CLI::App* publish_app = nullptr;
  PublishBenchOptions publish{HAYSTACK_SOURCE_DIR "/scenes/insertion/needle_wall_liver.scn", "", -1,
                              400, 0};

  int run() override {
    if (insertion_app && insertion_app->parsed()) {
      if (std::find(insertion.datasets.begin(), insertion.datasets.end(), "all") !=
          insertion.datasets.end()) {
        insertion.datasets.clear();
        for (int k = 1; k <= 12; ++k) insertion.datasets.push_back("DS" + std::to_string(k));
      }
      return benchInsertion(insertion, *factory);
    }
    if (publish_app && publish_app->parsed()) return benchPublish(publish, *factory);
    if (plan_app && plan_app->parsed()) {
      if (plan.budget == 0) {
        std::fprintf(stderr, "haystack bench plan: error: --budget must be at least 1\n");
        return 2;
      }
      return benchPlan(plan, *factory);
    }
    std::printf(
        "haystack bench fem: %d implicit steps of 0.01 s after one warm-up step\n"
        "  PCG stops at |r|/|b| <= 1e-3; 'vs LDL' is the largest node distance from the\n"
        "  SparseLDL run after the same steps.\n",
        steps);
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
    struct Case {
      Load load;
      const char* label;
    };
    const Case cases[] = {
        {Load::kPress, "pressed: 0.5 N on a 15 mm patch of the surface, no gravity"},
        {Load::kSag, "sagging under gravity from rest, held at one end (worst case)"},
    };
    for (const auto& m : meshes) {
      const std::string path = mesh_dir + "/" + m.file;
      if (!std::filesystem::exists(path)) {
        std::fprintf(stderr, "haystack bench: error: %s not found (--mesh-dir)\n", path.c_str());
        return 1;
      }
      const AddTopology topology = meshFile(path);
      // Fixed and loaded nodes from the mesh, so the benchmark needs no engine.
      const Regions body_regions = regions(topology, m.fixed_below_x);
      std::printf("\n  %s: %s\n", m.label, path.c_str());
      for (const auto& c : cases) {
        std::printf("   %s\n", c.label);
        std::vector<Vec3> reference;
        for (const auto& s : kSolvers) {
          try {
            const Result r = runSteps(
                bodyScene(topology, body_regions, c.load, m.method, m.young, s), steps, *factory);
            std::printf("    %-28s %9.2f ms/step  (%zu DoFs, moved up to %.1f mm", s.name,
                        r.ms_per_step, r.dofs, r.max_displacement * 1e3);
            if (reference.empty()) {
              reference = r.final_positions;
              std::printf(")\n");
            } else {
              std::printf(", vs LDL %.2g mm)\n", maxDistance(reference, r.final_positions) * 1e3);
            }
            printPhases(r, steps);
          } catch (const InputError& e) {
            std::fprintf(stderr, "%s", e.what());
            return 1;
          }
        }
      }
    }
    if (table) printScalingTable();
    return 0;
  }

  /// The nodes with x < below_x (fixed), and those within 15 mm of the surface point at the
  /// middle of the body's thinnest side (pressed inwards with kPressForce).
  Regions regions(const AddTopology& topology, double below_x) {
    SceneGraphBuilder mesh_only;
    topology(mesh_only.root());
    mesh_only.root().add("MechanicalObject", "dofs");
    auto scene = instantiateScene(mesh_only.description("bench"), *factory);
    auto* dofs = dynamic_cast<BaseMechanicalState*>(scene->root().findComponent("dofs"));
    const auto points = dofs->points();
    Vec3 low = points.front(), high = points.front();
    for (const auto& p : points) {
      low = low.cwiseMin(p);
      high = high.cwiseMax(p);
    }
    int axis = 0;
    (high - low).minCoeff(&axis);
    const Vec3 center = (low + high) / 2;
    std::size_t top = 0;
    double top_height = -1e300;
    for (std::size_t i = 0; i < points.size(); ++i) {
      Vec3 off = points[i] - center;
      off[axis] = 0;
      if (off.norm() < 0.02 && points[i][axis] > top_height) {
        top = i;
        top_height = points[i][axis];
      }
    }
    Regions out;
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (points[i].x() < below_x) out.fixed.push_back(i);
      if ((points[i] - points[top]).norm() < 0.015) out.pressed.push_back(i);
    }
    out.force[axis] = -kPressForce;
    return out;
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
      const double size = 0.2 / (2 * n);  // m, the cubes' edge
      const BoxMesh box(2 * n, n, n, 2 * n * size, n * size, n * size);
      const AddTopology topology = [&box](SceneNodeBuilder& body) {
        body.add("MeshTopology", "topology")
            .set("position", box.points)
            .set("tetrahedra", box.tetrahedra);
      };
      Regions clamped;
      for (int j = 0; j <= box.ny; ++j)
        for (int k = 0; k <= box.nz; ++k) clamped.fixed.push_back(box.node(0, j, k));
      counts.push_back(static_cast<double>(box.tetrahedra.size()));
      std::printf("    %10zu %8d", box.tetrahedra.size(), 3 * (2 * n + 1) * (n + 1) * (n + 1));
      for (std::size_t s = 0; s < std::size(kSolvers); ++s) {
        const Result r =
            runSteps(bodyScene(topology, clamped, Load::kSag, "large", 1000, kSolvers[s]),
                     std::max(3, steps / 4), *factory);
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
      ->check(kPositiveNumber);
  fem->add_option("--mesh-dir", command->mesh_dir, "folder with liver.msh and abdominal_wall.msh")
      ->capture_default_str();
  fem->add_option("--sizes", command->sizes, "tetrahedron counts of the scaling table")
      ->delimiter(',');
  fem->add_flag("!--no-table", command->table, "skip the scaling table");
  auto* insertion = sub->add_subcommand(
      "insertion", "One needle insertion through the wall into the liver, timed by phase");
  command->insertion_app = insertion;
  insertion->add_option("--scene", command->insertion.scene, "the insertion scene")
      ->capture_default_str();
  insertion->add_option("--max-steps", command->insertion.max_steps, "stop after this many steps")
      ->capture_default_str()
      ->check(kPositiveNumber);
  insertion->add_option("--trace", command->insertion.trace_every,
                        "print the tip and the constraints every N steps");
  insertion->add_flag("!--no-half-step", command->insertion.convergence, "skip the rerun at dt/2");
  command->insertion.datasets_dir = HAYSTACK_SOURCE_DIR "/scenes/datasets";
  insertion
      ->add_option("--datasets", command->insertion.datasets,
                   "datasets instead of --scene, e.g. DS1,DS5, or all: each one's default straight "
                   "insertion, as the paper's Fig. 7")
      ->delimiter(',')
      ->check(CLI::IsMember({"all", "DS1", "DS2", "DS3", "DS4", "DS5", "DS6", "DS7", "DS8", "DS9",
                             "DS10", "DS11", "DS12"}));
  insertion
      ->add_option("--datasets-dir", command->insertion.datasets_dir, "folder holding DSk/DSk.scn")
      ->capture_default_str();
  insertion
      ->add_option("--liver-sizes", command->insertion.liver_sizes,
                   "liver tetrahedra, e.g. 10000,20000,40000,80000: patient 1 meshed with each, "
                   "DS1's insertion timed on each, and how the time grows")
      ->delimiter(',')
      ->check(CLI::Range(100, 5'000'000));
  insertion->add_flag("--tight", command->insertion.tight,
                      "also run each insertion with tight solves (PCG to 1e-10, refreshed every "
                      "step; Gauss-Seidel to 1e-12 m) and print how far the tip and the target's "
                      "centre end from it");
  insertion->add_flag("--half-step", command->insertion.half_step,
                      "with --datasets: rerun each at dt/2 and print the tip's distance");
  insertion->add_option("--out", command->insertion.out,
                        "with --datasets: folder for bench_insertion.json and fig7_insertion.png");
  insertion
      ->add_option("--threads", command->insertion.threads,
                   "threads for the work inside a step (parallelODESolving); 0: one per core")
      ->capture_default_str()
      ->check(CLI::Range(0, 256));
  auto* plan = sub->add_subcommand(
      "plan", "The paper's Table 2 and Fig. 7: plans of the datasets by Haystack, DH and EX");
  command->plan_app = plan;
  command->plan.datasets_dir = HAYSTACK_SOURCE_DIR "/scenes/datasets";
  for (int k = 1; k <= 12; ++k) command->plan.datasets.push_back("DS" + std::to_string(k));
  plan->add_option("--datasets", command->plan.datasets, "datasets, e.g. DS1,DS5")
      ->delimiter(',')
      ->check(CLI::IsMember(
          {"DS1", "DS2", "DS3", "DS4", "DS5", "DS6", "DS7", "DS8", "DS9", "DS10", "DS11", "DS12"}));
  plan->add_option("--datasets-dir", command->plan.datasets_dir, "folder holding DSk/DSk.scn")
      ->capture_default_str();
  plan->add_option("--methods", command->plan.methods, "methods of hst, dh, ex")
      ->delimiter(',')
      ->check(CLI::IsMember({"hst", "dh", "ex"}));
  plan->add_option("--budget", command->plan.budget,
                   "EX's samples and DH's most simulations (defaults 1000); Haystack's stays 100");
  plan->add_option("--threads", command->plan.threads, "threads; 0: one per core")
      ->capture_default_str()
      ->check(CLI::Range(0, 256));
  plan->add_option("--seed", command->plan.seed, "EX's seed")->capture_default_str();
  plan->add_option("--out", command->plan.out, "folder for bench_plan.json and the charts (PNG)");
  auto* publish = sub->add_subcommand(
      "publish", "The cost of LCM broadcasting: the insertion scene with and without LCMPublisher");
  command->publish_app = publish;
  publish->add_option("--scene", command->publish.scene, "the insertion scene")
      ->capture_default_str();
  publish->add_option("--url", command->publish.url,
                      "LCM URL (default: $LCM_DEFAULT_URL, else udpm://239.255.76.67:7667?ttl=0)");
  publish
      ->add_option("--rate", command->publish.rate,
                   "messages a second on each channel (default: LCMPublisher's, 30; 0: every "
                   "step)")
      ->check(kNonNegativeNumber);
  publish->add_option("--max-steps", command->publish.max_steps, "stop after this many steps")
      ->capture_default_str()
      ->check(kPositiveNumber);
  publish
      ->add_option("--threads", command->publish.threads,
                   "threads for the work inside a step; 0: one per core")
      ->capture_default_str()
      ->check(CLI::Range(0, 256));
  return command;
}

}  // namespace haystack::tools
