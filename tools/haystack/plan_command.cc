// `haystack plan`: plans a needle trajectory on a scene that holds a PlanningProblem: the static
// planner (insertion zone, cost map, Nelder-Mead), then Haystack, DH or EX on simulated
// insertions (docs/planning.md); prints a live progress line and the insertion settings.

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <string>

#include "framework/error.h"
#include "plugins/lcm/lcm_connection.h"
#include "plugins/lcm/plan_broadcaster.h"
#include "plugins/planning/static_planner.h"
#include "tools/haystack/commands.h"
#include "tools/haystack/plan_output.h"
#include "tools/haystack/plan_runner.h"

namespace haystack::tools {

namespace {

struct PlanCommand : Command {
  PlanRequest request;
  std::string report, vtk_dir, png_dir, markups_dir;
  bool quiet = false;
  std::string lcm_url;
  CLI::Option* lcm_option = nullptr;

  int budget() const {
    if (request.budget > 0) return request.budget;
    if (request.method == "ex") return kExhaustiveBudget;
    if (request.method == "dh") return kDownhillBudget;
    if (request.method == "hst") return kHaystackBudget;
    return 1;
  }

  int run() override {
    if (request.budget == 0) {
      std::cerr << "haystack plan: error: --budget must be at least 1 simulation\n";
      return 2;
    }
    std::unique_ptr<lcmio::PlanBroadcaster> broadcaster;
    if (lcm_option->count() > 0) {
      try {
        broadcaster =
            std::make_unique<lcmio::PlanBroadcaster>(lcm_url, "HAYSTACK_", request.scene, budget());
      } catch (const lcmio::LcmError& e) {
        std::cerr << "haystack plan: error: --lcm: " << e.what() << "\n";
        return 1;
      }
    }
    ProgressPrinter printer(quiet, isatty(STDERR_FILENO) != 0);
    request.progress = [&printer, &broadcaster](const planning::PlanProgress& p) {
      printer.update(p);
      if (broadcaster) broadcaster->progress(p);
    };
    if (!quiet)
      std::printf("haystack plan: %s, method %s\n", request.scene.c_str(),
                  methodName(request.method));
    try {
      PlanRun run = runPlan(request, *factory);
      printer.finish();
      if (broadcaster) {
        broadcaster->result(run.plan.method.empty() ? request.method : run.plan.method,
                            run.staticSimulated(), run.result(), run.plan.simulations, run.seconds,
                            run.plan.stop_reason);
        if (!broadcaster->flush(5.0))
          std::cerr << "haystack plan: warning: LCM messages still queued after 5 s were dropped\n";
      }
      if (!quiet) printPlan(run, std::cout);
      if (!report.empty()) {
        writePlanReport(run, report);
        if (!quiet) std::printf("wrote %s\n", report.c_str());
      }
      if (!markups_dir.empty()) {
        writePlanMarkups(run, markups_dir);
        if (!quiet) std::printf("wrote 3D Slicer lines in %s\n", markups_dir.c_str());
      }
      if (!png_dir.empty()) {
        const int pictures = writePlanPictures(run, png_dir);
        if (!quiet) std::printf("wrote %d pictures in %s\n", pictures, png_dir.c_str());
      }
      if (!vtk_dir.empty()) {
        const int files = writePlanVtk(run, vtk_dir);
        if (!quiet)
          std::printf("wrote %d VTK files in %s (the planned insertion simulated again)\n", files,
                      vtk_dir.c_str());
      }
    } catch (const InputError& e) {
      printer.finish();
      std::cerr << e.what();
      if (std::string(e.what()).back() != '\n') std::cerr << "\n";
      std::cerr << "haystack plan: the scene could not be loaded\n";
      return 1;
    } catch (const planning::PlanningError& e) {
      printer.finish();
      std::cerr << "haystack plan: error: " << e.what() << "\n";
      return 1;
    } catch (const std::exception& e) {
      printer.finish();
      std::cerr << "haystack plan: error: " << e.what() << "\n";
      return 1;
    }
    return 0;
  }
};

}  // namespace

std::unique_ptr<Command> addPlanCommand(CLI::App& app) {
  auto command = std::make_unique<PlanCommand>();
  auto* sub = app.add_subcommand(
      "plan",
      "Plan a needle insertion on a scene with a PlanningProblem: the static plan (insertion "
      "zone, cost map, Nelder-Mead), then Haystack (hst), Nelder-Mead (dh) or an exhaustive "
      "search (ex) on simulated insertions, in which the needle bends and the tissue deforms");
  command->app = sub;
  PlanRequest& r = command->request;
  sub->add_option("scene", r.scene, "scene file with a PlanningProblem (.scn, SOFA's syntax)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--method,-m", r.method,
                  "static (the static plan, simulated once), hst (Haystack), dh (Nelder-Mead "
                  "downhill simplex on simulations), ex (exhaustive random search)")
      ->capture_default_str()
      ->check(CLI::IsMember({"static", "hst", "dh", "ex"}));
  sub->add_option("--threads", r.threads,
                  "threads: candidates simulated at once, and the work inside their steps; 0: "
                  "one per core")
      ->capture_default_str()
      ->check(CLI::Range(0, 256));
  sub->add_option("--budget", r.budget,
                  "simulations at most (ex: its samples, default 1000; hst 100; dh 1000)");
  sub->add_option("--seed", r.seed, "seed of ex's random samples")->capture_default_str();
  sub->add_option("--report", command->report, "write the JSON report (every candidate) here");
  sub->add_option("--vtk", command->vtk_dir,
                  "write VTK files (ParaView) of the static and deformed models and the "
                  "trajectories in this folder");
  sub->add_option("--png", command->png_dir,
                  "write pictures in this folder: the insertion zone's cost map and the static "
                  "vs planned trajectories");
  sub->add_option("--markups", command->markups_dir,
                  "write the static and planned trajectories as 3D Slicer lines (.mrk.json) in "
                  "this folder");
  command->lcm_option =
      sub->add_option("--lcm", command->lcm_url,
                      "broadcast the planner's progress and the plan over LCM at this URL "
                      "(channels HAYSTACK_PLAN_PROGRESS, HAYSTACK_PLAN_RESULT; \"\": "
                      "$LCM_DEFAULT_URL or udpm://239.255.76.67:7667?ttl=0)")
          ->expected(0, 1);
  addDataPathOption(sub);
  sub->add_flag("--quiet,-q", command->quiet, "print nothing but errors");
  return command;
}

}  // namespace haystack::tools
