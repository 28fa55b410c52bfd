#pragma once

#include <string>
#include <vector>

#include "framework/factory.h"

namespace haystack::tools {

struct PlanBenchOptions {
  std::string datasets_dir;                    // holds DSk/DSk.scn
  std::vector<std::string> datasets;           // "DS1", ...
  std::vector<std::string> methods = {"hst"};  // of "hst", "dh", "ex"
  int budget = -1;  // EX's samples and DH's most simulations (-1: their defaults); HST: 100
  int threads = 0;  // 0: one per core
  std::uint64_t seed = 1;
  std::string out;  // folder for bench_plan.json and the charts ("": none)
};

/// The paper's Table 2 on the datasets: per dataset the static plan simulated (T_D, f(T_D)) and,
/// per method, simulations, time and f(T_Dopt), beside the paper's; averages; Fig. 7's target
/// and tip displacements; time per plan and per simulation and the parallel efficiency.
int benchPlan(const PlanBenchOptions& options, const Factory& factory);

}  // namespace haystack::tools
