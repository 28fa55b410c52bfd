// `haystack bench insertion`: one full needle insertion in the wall-and-liver scene, timed by
// phase, with the tip's end position at dt and dt/2.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "components/constraint/needle_insertion_constraint.h"
#include "components/constraintsolver/generic_constraint_solver.h"
#include "components/controller/needle_insertion_controller.h"
#include "framework/base_mechanical_state.h"
#include "framework/scene_loader.h"
#include "tools/haystack/bench_insertion.h"

namespace haystack::tools {

namespace {

using Clock = std::chrono::steady_clock;
using components::GenericConstraintSolver;
using components::InsertionStatus;
using components::NeedleInsertionConstraint;
using components::NeedleInsertionController;

const char* statusName(InsertionStatus s) {
  return s == InsertionStatus::kInserting ? "still inserting (step limit)"
                                          : components::insertionStatusName(s);
}

struct Run {
  double seconds = 0;
  int steps = 0;
  Vec3 tip = Vec3::Zero();
  InsertionStatus status = InsertionStatus::kInserting;
  std::optional<components::ObstacleHit> hit;
  std::map<std::string, TimingStats::Entry> phases;
  std::vector<std::pair<std::string, bool>> punctures;
  double target_motion = 0;  // m, of the target's centroid
  double dt = 0;             // s
  long sweeps = 0;           // Gauss-Seidel sweeps, all steps
  int most_sweeps = 0;
  long unconverged = 0;    // steps stopped at maxIterations
  double worst_error = 0;  // m, the largest error of those
};

Vec3 centroid(const std::vector<Vec3>& points) {
  Vec3 c = Vec3::Zero();
  for (const auto& p : points) c += p;
  return points.empty() ? c : Vec3(c / static_cast<double>(points.size()));
}

Run insert(const std::string& path, double dt, int max_steps, int trace_every, int threads,
           const Factory& factory) {
  SceneOptions options;
  options.pool = std::make_shared<ThreadPool>(threads);
  auto scene = loadScene(path, factory, options);
  if (dt > 0) static_cast<Data<double>*>(scene->root().findField("dt"))->setValue(dt);
  auto* controller = scene->root().get<NeedleInsertionController>(Search::kDown);
  if (!controller) throw std::runtime_error(path + ": no NeedleInsertionController in the scene");
  auto constraints = scene->root().getAll<NeedleInsertionConstraint>(Search::kDown);
  auto* target =
      dynamic_cast<BaseMechanicalState*>(scene->root().findComponent("/Liver/Tumour/surface"));
  const Vec3 target_start = target ? centroid(target->points()) : Vec3::Zero();
  Run run;
  run.dt = scene->root().dt();
  const auto start = Clock::now();
  auto* needle = dynamic_cast<BaseMechanicalState*>(scene->root().findComponent("/Needle/frames"));
  auto* gauss_seidel = scene->root().get<GenericConstraintSolver>(Search::kDown);
  while (controller->status() == InsertionStatus::kInserting && run.steps < max_steps) {
    scene->step();
    ++run.steps;
    if (gauss_seidel) {
      run.sweeps += gauss_seidel->lastResult().iterations;
      run.most_sweeps = std::max(run.most_sweeps, gauss_seidel->lastResult().iterations);
    }
    if (trace_every > 0 && run.steps % trace_every == 0 && needle) {
      const Vec3 tip = needle->points().back();
      std::printf("    step %4d  depth %6.2f mm  tip (%6.2f, %6.2f, %7.2f) mm", run.steps,
                  1e3 * controller->depth(), 1e3 * tip.x(), 1e3 * tip.y(), 1e3 * tip.z());
      for (auto* c : constraints)
        std::printf("  | %s: %s %.3f N, %zu points", c->name().c_str(),
                    c->punctured() ? (c->tipOutside() ? "through" : "in") : "contact",
                    c->punctured() ? c->axialForce() : c->contactForce(), c->shaftPoints().size());
      std::printf("\n");
    }
  }
  run.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  run.status = controller->status();
  run.hit = controller->obstacleHit();
  run.phases = scene->timing().entries();
  if (needle) run.tip = needle->points().back();
  for (auto* c : constraints) run.punctures.emplace_back(c->name(), c->punctured());
  if (target) run.target_motion = (centroid(target->points()) - target_start).norm();
  if (gauss_seidel) {
    run.unconverged = gauss_seidel->unconvergedSteps();
    run.worst_error = gauss_seidel->largestUnconvergedError();
  }
  return run;
}

}  // namespace

int benchInsertion(const InsertionBenchOptions& options, const Factory& factory) {
  try {
    std::printf("haystack bench insertion: %s\n", options.scene.c_str());
    const Run run =
        insert(options.scene, 0, options.max_steps, options.trace_every, options.threads, factory);
    std::printf("  %d steps, %.2f s wall time, %.1f ms per step; ended: %s\n", run.steps,
                run.seconds, 1e3 * run.seconds / std::max(run.steps, 1), statusName(run.status));
    if (run.hit)
      std::printf("  obstacle %s met at (%.2f, %.2f, %.2f) mm, %.1f mm behind the tip\n",
                  run.hit->path.c_str(), 1e3 * run.hit->point.x(), 1e3 * run.hit->point.y(),
                  1e3 * run.hit->point.z(), 1e3 * run.hit->from_tip);
    for (const auto& [name, punctured] : run.punctures)
      std::printf("  %-24s %s\n", name.c_str(), punctured ? "punctured" : "not punctured");
    std::printf("  tip at (%.2f, %.2f, %.2f) mm; the target's centre moved %.2f mm\n",
                1e3 * run.tip.x(), 1e3 * run.tip.y(), 1e3 * run.tip.z(), 1e3 * run.target_motion);
    std::printf(
        "  Gauss-Seidel: %.1f sweeps per step (at most %d); %ld step(s) stopped unconverged "
        "(largest error %.3g m)\n",
        static_cast<double>(run.sweeps) / std::max(run.steps, 1), run.most_sweeps, run.unconverged,
        run.worst_error);
    std::printf("  time per step by phase:\n");
    for (const auto& [phase, entry] : run.phases)
      std::printf("    %-40s %9.3f ms/step  (%ld calls)\n", phase.c_str(),
                  entry.seconds * 1e3 / std::max(run.steps, 1), entry.calls);
    if (options.convergence) {
      const double dt = run.dt;
      const Run half =
          insert(options.scene, dt / 2, 2 * options.max_steps, 0, options.threads, factory);
      std::printf(
          "  at dt/2 = %g s: %d steps, %.2f s; tip at (%.2f, %.2f, %.2f) mm, %.3f mm from "
          "the dt run; ended: %s\n",
          dt / 2, half.steps, half.seconds, 1e3 * half.tip.x(), 1e3 * half.tip.y(),
          1e3 * half.tip.z(), 1e3 * (half.tip - run.tip).norm(), statusName(half.status));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "haystack bench insertion: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace haystack::tools
