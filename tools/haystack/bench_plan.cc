// `haystack bench plan`: the paper's Table 2 and Fig. 7 on the datasets DS1..DS12, ours beside
// the paper's figures.

#include "tools/haystack/bench_plan.h"

#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "framework/error.h"
#include "plugins/planning/plan_report.h"
#include "plugins/planning/static_planner.h"
#include "tools/haystack/plan_runner.h"
#include "tools/render/chart.h"

namespace haystack::tools {

using namespace planning;

namespace {

/// Table 2 of Hamzé et al. 2016: the static plan simulated, and per method simulations, time (s,
/// on a 2.67 GHz Core i7) and f(T_Dopt).
struct PaperMethod {
  int simulations;
  double seconds;
  double f;
};
struct PaperRow {
  const char* dataset;
  const char* result;
  double f_static;
  PaperMethod ex, dh, hst;
};
constexpr PaperRow kPaper[] = {
    {"DS1", "Miss target", 1, {1000, 16908, 0.12}, {52, 768, 0.27}, {21, 381, 0.09}},
    {"DS2", "Hit obstacle", 1, {1000, 15823, 0.0860}, {66, 1345, 0.33}, {13, 241, 0.123}},
    {"DS3", "Hit target", 0.62, {1000, 18980, 0.26}, {77, 1512, 0.36}, {25, 241, 0.18}},
    {"DS4", "Hit target", 0.79, {1000, 21473, 0.094}, {47, 806, 0.38}, {21, 384, 0.221}},
    {"DS5", "Miss target", 1, {1000, 18262, 0.13}, {281, 3018, 0.22}, {27, 433, 0.232}},
    {"DS6", "Miss target", 1, {1000, 22411, 0.162}, {347, 4163, 0.42}, {31, 493, 0.191}},
    {"DS7", "Miss target", 1, {1000, 15331, 0.15}, {94, 1618, 0.57}, {19, 330, 0.19}},
    {"DS8", "Hit target", 0.42, {1000, 12776, 0.23}, {156, 2349, 0.19}, {21, 346, 0.11}},
    {"DS9", "Miss target", 1, {1000, 16864, 0.18}, {173, 2672, 0.23}, {29, 437, 0.18}},
    {"DS10", "Miss target", 1, {1000, 23026, 0.17}, {41, 387, 0.23}, {37, 455, 0.17}},
    {"DS11", "Hit obstacle", 1, {1000, 27885, 0.14}, {67, 693, 0.31}, {15, 284, 0.172}},
    {"DS12", "Hit target", 0.89, {1000, 20751, 0.12}, {78, 632, 0.48}, {17, 310, 0.164}},
};
constexpr PaperMethod kPaperAverage[] = {{1000, 19208, 0.15}, {123, 1664, 0.33}, {23, 373, 0.169}};

const PaperRow* paperRow(const std::string& dataset) {
  for (const PaperRow& row : kPaper)
    if (dataset == row.dataset) return &row;
  return nullptr;
}

const PaperMethod& paperMethod(const PaperRow& row, const std::string& method) {
  return method == "ex" ? row.ex : method == "dh" ? row.dh : row.hst;
}

const PaperMethod& paperAverage(const std::string& method) {
  return kPaperAverage[method == "ex" ? 0 : method == "dh" ? 1 : 2];
}

std::string upper(std::string s) {
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

struct MethodResult {
  std::string method;
  int simulations = 0;
  double seconds = 0;
  double f = 1;
  Outcome outcome = Outcome::kFailed;
  double busy_seconds = 0;   // summed set-up and simulation time of its candidates
  double setup_seconds = 0;  // summed set-up time of its candidates
  double efficiency = 0;     // busy / (seconds · threads)
  double best_distance = 0;  // m, |E_D - C_D| of the best candidate
  std::string stop_reason;   // why the method stopped
};

struct DatasetResult {
  std::string dataset;
  Outcome static_outcome = Outcome::kFailed;
  double static_f = 1;
  double target_motion = 0;  // m, |C_D - C| of T_D
  double tip_motion = 0;     // m, the simulated tip from the static plan's tip
  double static_seconds = 0;
  std::vector<MethodResult> methods;
};

render::Rgb methodColour(const std::string& method) {
  if (method == "ex") return {230, 140, 30};  // the paper's figures: EX orange, DH blue, HST green
  if (method == "dh") return {40, 100, 220};
  return {40, 160, 70};
}

/// Table 2's simulations and f(T_Dopt) per dataset and method, ours and the paper's, and Fig. 7's
/// displacements, as PNG charts in `dir`.
void writeBenchCharts(const std::vector<DatasetResult>& results,
                      const std::vector<std::string>& methods, const std::string& dir) {
  render::BarChart sims, f;
  sims.title = "simulations per plan: ours (solid) and the paper's (hatched)";
  sims.y_label = "simulations";
  sims.log_scale = true;
  f.title = "f(T_Dopt): ours (solid) and the paper's (hatched)";
  f.y_label = "f";
  render::PointChart motion;
  motion.title = "the static plan simulated: displacements (the paper's Fig. 7)";
  motion.y_label = "mm";
  for (const DatasetResult& row : results) {
    sims.categories.push_back(row.dataset);
    f.categories.push_back(row.dataset);
    motion.categories.push_back(row.dataset);
  }
  for (const std::string& method : methods) {
    render::BarSeries ours_sims{upper(method), {}, methodColour(method), false};
    render::BarSeries ours_f{upper(method), {}, methodColour(method), false};
    render::BarSeries paper_sims{upper(method) + " (paper)", {}, methodColour(method), true};
    render::BarSeries paper_f{upper(method) + " (paper)", {}, methodColour(method), true};
    bool all_in_paper = true;
    for (const DatasetResult& row : results) {
      const MethodResult* r = nullptr;
      for (const MethodResult& m : row.methods)
        if (m.method == method) r = &m;
      ours_sims.values.push_back(r ? std::max(1, r->simulations) : 1);
      ours_f.values.push_back(r ? r->f : 1);
      const PaperRow* paper = paperRow(row.dataset);
      all_in_paper &= paper != nullptr;
      paper_sims.values.push_back(paper ? paperMethod(*paper, method).simulations : 1);
      paper_f.values.push_back(paper ? paperMethod(*paper, method).f : 0);
    }
    sims.series.push_back(ours_sims);
    f.series.push_back(ours_f);
    if (all_in_paper) {
      sims.series.push_back(paper_sims);
      f.series.push_back(paper_f);
    }
  }
  render::PointSeries target{"target centre", {}, {40, 160, 70}, render::Marker::kCircle};
  render::PointSeries tip{"needle tip", {}, {215, 40, 30}, render::Marker::kSquare};
  for (const DatasetResult& row : results) {
    target.values.push_back(1e3 * row.target_motion);
    tip.values.push_back(1e3 * row.tip_motion);
  }
  motion.series = {target, tip};
  render::writeBarChart(sims, dir + "/table2_simulations.png", 1200, 520);
  render::writeBarChart(f, dir + "/table2_f.png", 1200, 520);
  render::writePointChart(motion, dir + "/fig7_displacements.png", 1000, 480);
}

}  // namespace

int benchPlan(const PlanBenchOptions& options, const Factory& factory) {
  std::vector<DatasetResult> results;
  int threads = 0;
  std::printf("haystack bench plan: %zu dataset(s), method(s)", options.datasets.size());
  for (const auto& m : options.methods) std::printf(" %s", m.c_str());
  std::printf("\n");
  for (const std::string& dataset : options.datasets) {
    PlanRequest request;
    request.scene = options.datasets_dir + "/" + dataset + "/" + dataset + ".scn";
    request.threads = options.threads;
    request.seed = options.seed;
    request.method = "static";
    DatasetResult row;
    row.dataset = dataset;
    try {
      PlanRun run = preparePlan(request, factory);
      threads = run.threads;
      row.static_seconds = run.static_seconds;
      for (const std::string& method : options.methods) {
        run.request.method = method;
        run.request.budget = method == "hst" ? -1 : options.budget;
        const auto before = run.simulator->costs();
        planDeformable(run);
        const auto after = run.simulator->costs();
        MethodResult r;
        r.method = method;
        r.simulations = run.plan.simulations;
        r.seconds = run.plan.seconds;
        r.f = run.plan.best.f();
        r.outcome = run.plan.best.outcome;
        r.best_distance = run.plan.best.distance_to_centre;
        r.stop_reason = run.plan.stop_reason;
        r.busy_seconds = (after.setup_seconds + after.simulation_seconds) -
                         (before.setup_seconds + before.simulation_seconds);
        r.setup_seconds = after.setup_seconds - before.setup_seconds;
        r.efficiency = r.seconds > 0 ? r.busy_seconds / (r.seconds * run.threads) : 0;
        const Evaluation& initial = run.plan.initial;
        row.static_outcome = initial.outcome;
        row.static_f = initial.f();
        row.target_motion = (initial.target_centre_after - initial.target_centre_before).norm();
        row.tip_motion = (initial.tip - (initial.settings.entry +
                                         initial.settings.depth * initial.settings.direction))
                             .norm();
        row.methods.push_back(r);
        std::printf("  %-5s %-4s %4d simulations %8.1f s  f(T_Dopt) %.3f  (%s, %.1f mm from C_D)\n",
                    dataset.c_str(), upper(method).c_str(), r.simulations, r.seconds, r.f,
                    outcomeName(r.outcome), 1e3 * r.best_distance);
        std::printf("        stop: %s\n", r.stop_reason.c_str());
        std::fflush(stdout);
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "haystack bench plan: %s: %s\n", dataset.c_str(), e.what());
      return 1;
    }
    results.push_back(std::move(row));
  }

  // Table 2, ours beside the paper's.
  std::printf(
      "\nTable 2 (ours | the paper's, Hamze et al. 2016, on a 2.67 GHz Core i7; time in s)\n");
  std::printf("%-5s %-13s %-6s %-4s %6s %9s %10s | %-13s %-6s %6s %9s %10s\n", "data", "T_D",
              "f(T_D)", "alg", "#sims", "time", "f(T_Dopt)", "T_D", "f(T_D)", "#sims", "time",
              "f(T_Dopt)");
  // Per method: simulations, seconds, f, count, efficiency, set-up s, busy s.
  std::map<std::string, std::array<double, 7>> sums;
  for (const DatasetResult& row : results) {
    const PaperRow* paper = paperRow(row.dataset);
    for (const MethodResult& r : row.methods) {
      std::printf("%-5s %-13s %6.3f %-4s %6d %9.1f %10.3f | ", row.dataset.c_str(),
                  tableOutcome(row.static_outcome), row.static_f, upper(r.method).c_str(),
                  r.simulations, r.seconds, r.f);
      if (paper) {
        const PaperMethod& p = paperMethod(*paper, r.method);
        std::printf("%-13s %6.2f %6d %9.0f %10.3f\n", paper->result, paper->f_static, p.simulations,
                    p.seconds, p.f);
      } else {
        std::printf("(not in the paper)\n");
      }
      auto& s = sums[r.method];
      s[0] += r.simulations;
      s[1] += r.seconds;
      s[2] += r.f;
      s[3] += 1;
      s[4] += r.efficiency;
      s[5] += r.setup_seconds;
      s[6] += r.busy_seconds;
    }
  }
  std::printf(
      "Averages on %d thread(s) (ours | the paper's over its 12 datasets; a simulation's time is "
      "its own, while the plan's wall time divides it by the candidates run at once):\n",
      threads);
  for (const auto& [method, s] : sums) {
    const PaperMethod& p = paperAverage(method);
    const double sims_done = std::max(s[0], 1.0);
    std::printf(
        "  %-4s %6.1f simulations, %7.1f s per plan, %6.2f s of wall time per simulation "
        "(each %5.2f s, of which set-up %.3f s), f(T_Dopt) %.3f, parallel efficiency %3.0f%%"
        "  | %4d, %6.0f s, %5.1f s, f %.3f\n",
        upper(method).c_str(), s[0] / s[3], s[1] / s[3], s[1] / sims_done, s[6] / sims_done,
        s[5] / sims_done, s[2] / s[3], 100 * s[4] / s[3], p.simulations, p.seconds,
        p.seconds / p.simulations, p.f);
  }
  // The speed goals: a Haystack plan of DS1 within 20 s; EX's 1000 simulations within 15 min
  // (at the wall time per simulation measured here, EX's if it ran, else all methods').
  for (const DatasetResult& row : results)
    if (row.dataset == "DS1")
      for (const MethodResult& r : row.methods)
        if (r.method == "hst")
          std::printf("Goal: a Haystack plan of DS1 within 20 s: %.1f s (%d simulations)\n",
                      r.seconds, r.simulations);
  {
    double seconds = 0, simulations = 0;
    const bool ex = sums.count("ex") > 0;
    for (const auto& [method, s] : sums)
      if (!ex || method == "ex") {
        simulations += s[0];
        seconds += s[1];
      }
    if (simulations > 0)
      std::printf(
          "Goal: EX's 1000 simulations within 15 min on %d thread(s): %.1f min at %.2f s of wall "
          "time per simulation (%s)\n",
          threads, 1000 * seconds / simulations / 60, seconds / simulations,
          ex ? "EX's, measured" : "measured on the methods run; EX not run");
  }
  std::printf(
      "\nFig. 7 (the static plan simulated: displacement of the target's centre and of the "
      "needle's tip from the static plan, mm)\n");
  for (const DatasetResult& row : results)
    std::printf("  %-5s target centre %6.2f   tip %6.2f\n", row.dataset.c_str(),
                1e3 * row.target_motion, 1e3 * row.tip_motion);

  if (!options.out.empty()) {
    std::filesystem::create_directories(options.out);
    nlohmann::json rows = nlohmann::json::array();
    for (const DatasetResult& row : results) {
      nlohmann::json methods = nlohmann::json::array();
      const PaperRow* paper = paperRow(row.dataset);
      for (const MethodResult& r : row.methods) {
        nlohmann::json m = {{"method", r.method},
                            {"simulations", r.simulations},
                            {"seconds", r.seconds},
                            {"f_opt", r.f},
                            {"outcome", outcomeName(r.outcome)},
                            {"parallel_efficiency", r.efficiency},
                            {"setup_s", r.setup_seconds},
                            {"busy_s", r.busy_seconds},
                            {"best_distance_mm", 1e3 * r.best_distance},
                            {"stop_reason", r.stop_reason}};
        if (paper) {
          const PaperMethod& p = paperMethod(*paper, r.method);
          m["paper"] = {{"simulations", p.simulations}, {"seconds", p.seconds}, {"f_opt", p.f}};
        }
        methods.push_back(m);
      }
      rows.push_back({{"dataset", row.dataset},
                      {"static_outcome", tableOutcome(row.static_outcome)},
                      {"static_f", row.static_f},
                      {"target_motion_mm", 1e3 * row.target_motion},
                      {"tip_motion_mm", 1e3 * row.tip_motion},
                      {"static_plan_s", row.static_seconds},
                      {"methods", methods}});
    }
    const std::string json_path = options.out + "/bench_plan.json";
    std::ofstream(json_path) << nlohmann::json{{"threads", threads}, {"rows", rows}}.dump(1)
                             << "\n";
    writeBenchCharts(results, options.methods, options.out);
    std::printf(
        "\nwrote %s and the charts table2_simulations.png, table2_f.png, "
        "fig7_displacements.png\n",
        json_path.c_str());
  }
  return 0;
}

}  // namespace haystack::tools
