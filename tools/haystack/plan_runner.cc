#include "tools/haystack/plan_runner.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "framework/scene_loader.h"
#include "plugins/planning/deformed_evaluation.h"
#include "plugins/planning/downhill_planner.h"
#include "plugins/planning/exhaustive_planner.h"
#include "plugins/planning/haystack_planner.h"
#include "plugins/planning/plan_report.h"

namespace haystack::tools {

using namespace planning;

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string mm(const Vec3& p) {
  char text[96];
  std::snprintf(text, sizeof text, "(%.1f, %.1f, %.1f) mm", 1e3 * p.x(), 1e3 * p.y(), 1e3 * p.z());
  return text;
}

/// The target must be inside the body: on the inner side of the skin where the skin is nearest.
void checkTargetInsideBody(const StaticEnvironment& environment, const std::string& scene) {
  const Vec3 c = environment.targetCentre();
  const Vec3 on_skin = environment.projectOnSkin(c);
  const double outside = (c - on_skin).dot(environment.skinNormal(on_skin));
  if (outside >= 0) {
    char text[64];
    std::snprintf(text, sizeof text, "%.1f mm", 1e3 * (c - on_skin).norm());
    throw PlanningError(scene + ": the target's centre " + mm(c) +
                        " lies outside the body: it is on the outer side of the skin, " + text +
                        " from it (the PlanningProblem's target must be inside the skin)");
  }
}

int budgetOr(int budget, int fallback) { return budget < 0 ? fallback : budget; }

nlohmann::json vec(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json pathJson(const PathEvaluation& p) {
  nlohmann::json j = {{"settings", settingsJson(p.settings)},
                      {"feasible", p.feasible()},
                      {"cost", termsJson(p.terms)},
                      {"ablation_radius_mm", 1e3 * p.ablation.radius},
                      {"ablation_volume_mm3", 1e9 * p.ablation.volume}};
  if (p.violation) j["violation"] = p.violation->message;
  return j;
}

void writeJson(const std::string& path, const nlohmann::json& j) {
  std::ofstream out(path);
  out << j.dump(1) << "\n";
  if (!out) throw std::runtime_error("cannot write \"" + path + "\"");
}

}  // namespace

const char* tableOutcome(Outcome outcome) {
  switch (outcome) {
    case Outcome::kReachedTarget:
      return "Hit target";
    case Outcome::kMissedTarget:
      return "Miss target";
    case Outcome::kHitObstacle:
      return "Hit obstacle";
    case Outcome::kFailed:
      return "Failed";
  }
  return "?";
}

void checkRequest(const PlanRequest& request) {
  const std::string& m = request.method;
  if (m != "static" && m != "hst" && m != "dh" && m != "ex")
    throw std::invalid_argument("unknown method \"" + m + "\": expected static, hst, dh or ex");
  if (request.budget == 0 || request.budget < -1)
    throw std::invalid_argument("the budget must be at least 1 simulation (got " +
                                std::to_string(request.budget) + ")");
}

PlanRun preparePlan(const PlanRequest& request, const Factory& factory) {
  checkRequest(request);
  const auto start = Clock::now();
  PlanRun run;
  run.request = request;
  SceneDescription description = parseSceneFile(request.scene);
  auto pool = std::make_shared<ThreadPool>(request.threads);
  run.threads = pool->size();
  run.simulator = std::make_unique<InsertionSimulator>(std::move(description), factory, pool);
  run.load_seconds = secondsSince(start);

  const auto static_start = Clock::now();
  try {
    run.environment = std::make_unique<StaticEnvironment>(run.simulator->staticGeometry(),
                                                          run.simulator->parameters());
  } catch (const std::invalid_argument& e) {
    throw PlanningError(request.scene + ": " + e.what());
  }
  checkTargetInsideBody(*run.environment, request.scene);
  try {
    run.static_plan = planStatic(*run.environment);
  } catch (const PlanningError& e) {
    throw PlanningError(request.scene + ": " + e.what());
  }
  run.static_seconds = secondsSince(static_start);
  const StaticEnvironment& environment = *run.environment;
  run.simulator->setEvaluation(
      [&environment](const SimulatedInsertion& s) { return evaluateDeformed(s, environment); });
  run.seconds = secondsSince(start);
  return run;
}

void planDeformable(PlanRun& run) {
  const PlanRequest& request = run.request;
  checkRequest(request);
  const std::string& m = request.method;
  const auto start = Clock::now();
  const StaticEnvironment& environment = *run.environment;
  const InsertionSettings& static_settings = run.static_plan.bestSettings();
  InsertionSimulator& simulator = *run.simulator;
  if (m == "static") {
    const auto deformable_start = Clock::now();
    Evaluation e = simulator.evaluate({static_settings}).front();
    e.index = 1;
    e.phase = "initial";
    run.plan.method = "static";
    run.plan.initial = e;
    run.plan.best = e;
    run.plan.evaluations = {e};
    run.plan.simulations = 1;
    run.plan.seconds = secondsSince(deformable_start);
    run.plan.stop_reason = "the static plan, simulated once";
    if (request.progress) {
      PlanProgress p;
      p.method = "static";
      p.phase = "initial";
      p.simulations = 1;
      p.best_f = e.f();
      p.last = &run.plan.evaluations.back();
      request.progress(p);
    }
  } else if (m == "hst") {
    HaystackOptions options;
    options.max_simulations = budgetOr(request.budget, kHaystackBudget);
    run.plan = planHaystack(simulator, environment, static_settings, options, request.progress);
  } else if (m == "dh") {
    DownhillOptions options;
    options.max_simulations = budgetOr(request.budget, kDownhillBudget);
    run.plan = planDownhill(simulator, environment, static_settings, options, request.progress);
  } else {
    ExhaustiveOptions options;
    options.budget = budgetOr(request.budget, kExhaustiveBudget);
    options.seed = request.seed;
    run.plan = planExhaustive(simulator, environment, static_settings, options, request.progress);
  }
  run.seconds += secondsSince(start);
}

PlanRun runPlan(const PlanRequest& request, const Factory& factory) {
  PlanRun run = preparePlan(request, factory);
  planDeformable(run);
  return run;
}

void writePlanReport(const PlanRun& run, const std::string& path) {
  const StaticPlan& s = run.static_plan;
  nlohmann::json removed = nlohmann::json::array();
  for (const auto& t : s.zone.removed)
    removed.push_back(
        {{"constraint", constraintName(t.constraint)}, {"paths", t.tally}, {"samples", t.samples}});
  nlohmann::json components = nlohmann::json::array();
  for (const auto& c : s.selection.components)
    components.push_back(
        {{"samples", c.samples.size()}, {"start_m", vec(c.start)}, {"best_f", c.best_f}});
  nlohmann::json optima = nlohmann::json::array();
  for (const auto& o : s.optima)
    optima.push_back({{"start_m", vec(o.start)},
                      {"initial", pathJson(o.initial)},
                      {"optimum", pathJson(o.optimum)},
                      {"evaluations", o.evaluations},
                      {"stop_reason", o.stop_reason}});
  const PlanningParameters& p = run.simulator->parameters();
  const InsertionSimulator::Costs costs = run.simulator->costs();
  const double per = costs.simulations > 0 ? 1.0 / costs.simulations : 0.0;
  const nlohmann::json report = {{"scene", run.request.scene},
                                 {"method", run.request.method},
                                 {"threads", run.threads},
                                 {"seed", run.request.seed},
                                 {"budget", run.request.budget},
                                 {"problem",
                                  {{"needle_radius_m", p.needle_radius},
                                   {"max_depth_m", p.max_depth},
                                   {"ablation_margin_m", p.ablation_margin},
                                   {"ablation_aspect", p.ablation_aspect},
                                   {"weights", {p.weights[0], p.weights[1], p.weights[2]}},
                                   {"vessel_distance_m", p.vessel_distance},
                                   {"bone_distance_m", p.bone_distance},
                                   {"max_incidence_rad", p.max_incidence},
                                   {"coordinate_system", run.simulator->coordinateSystem()},
                                   {"target_centre_m", vec(run.environment->targetCentre())},
                                   {"target_volume_mm3", 1e9 * run.environment->targetVolume()}}},
                                 {"static",
                                  {{"zone",
                                    {{"samples", s.zone.samples.size()},
                                     {"feasible", s.zone.feasible},
                                     {"removed", removed},
                                     {"seconds", s.zone.seconds}}},
                                   {"epsilon1", s.selection.epsilon1},
                                   {"f_min", s.selection.f_min},
                                   {"components", components},
                                   {"optima", optima},
                                   {"best", s.best},
                                   {"plan", pathJson(s.bestOptimum().optimum)},
                                   {"evaluations", s.evaluations},
                                   {"seconds", run.static_seconds}}},
                                 {"deformable", deformablePlanJson(run.plan)},
                                 {"result", evaluationJson(run.result())},
                                 {"costs",
                                  {{"load_s", run.load_seconds},
                                   {"static_s", run.static_seconds},
                                   {"instances", costs.instances},
                                   {"instance_s", costs.instance_seconds},
                                   {"simulations", costs.simulations},
                                   {"setup_s_per_simulation", costs.setup_seconds * per},
                                   {"simulation_s_per_simulation", costs.simulation_seconds * per},
                                   {"steps", costs.steps},
                                   {"seconds", run.seconds}}}};
  writeJson(path, report);
}

const PlanRun::Replay& replayPlanned(PlanRun& run) {
  if (!run.replay) {
    auto replay = std::make_unique<PlanRun::Replay>();
    replay->insertion = run.simulator->simulate(run.result().settings, &replay->model);
    run.replay = std::move(replay);
  }
  return *run.replay;
}

int writePlanVtk(PlanRun& run, const std::string& dir) {
  std::filesystem::create_directories(dir);
  int files = 0;
  files += static_cast<int>(writeModelVtk(dir, "static", run.simulator->staticModel()).size());
  files += static_cast<int>(writeModelVtk(dir, "planned", replayPlanned(run).model).size());
  const InsertionSettings& s = run.static_plan.bestSettings();
  writePolylineVtk(dir + "/trajectory_static_straight.vtk",
                   {s.entry, s.entry + s.depth * s.direction},
                   "the static plan's straight trajectory");
  writePolylineVtk(dir + "/trajectory_static_simulated.vtk", run.staticSimulated().needle,
                   "the static plan, simulated: the needle's axis at the end");
  writePolylineVtk(dir + "/trajectory_planned.vtk", run.result().needle,
                   "the planned insertion, simulated: the needle's axis at the end");
  return files + 3;
}

void writePlanMarkups(const PlanRun& run, const std::string& dir) {
  std::filesystem::create_directories(dir);
  const InsertionSettings& s = run.static_plan.bestSettings();
  const InsertionSettings& p = run.result().settings;
  const std::string& frame = run.simulator->coordinateSystem();
  writeSlicerLine(dir + "/static_plan.mrk.json", "static plan", s.entry,
                  s.entry + s.depth * s.direction, frame);
  writeSlicerLine(dir + "/planned.mrk.json", "planned insertion", p.entry,
                  p.entry + p.depth * p.direction, frame);
}

}  // namespace haystack::tools
