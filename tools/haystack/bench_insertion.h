#pragma once

#include <string>
#include <vector>

#include "framework/factory.h"

namespace haystack::tools {

struct InsertionBenchOptions {
  std::string scene;
  /// Datasets (DS1..DS12) instead of `scene`: each one's default straight insertion, and the
  /// paper's Fig. 7 (the target's and the tip's displacements) as a table, JSON and PNG in `out`.
  std::vector<std::string> datasets;
  std::string datasets_dir;
  std::string out;
  int max_steps = 1000;
  bool convergence = true;  // rerun at dt/2 (a single scene; with datasets only if half_step)
  bool half_step = false;   // with datasets: rerun each at dt/2
  bool tight = false;       // also run each with tight linear and constraint solves, compare
  int trace_every = 0;      // print the state every this many steps (0: never)
  /// Liver sizes (tetrahedra) instead of `scene`: patient 1 meshed with each, DS1's insertion
  /// timed on each, and the growth exponent.
  std::vector<int> liver_sizes = {};
  int threads = 0;  // threads for the work inside a step (0: one per core)
};

/// Runs one insertion until the scene's NeedleInsertionController stops (or one per dataset);
/// prints the figures. Returns 1 on an error.
int benchInsertion(const InsertionBenchOptions& options, const Factory& factory);

}  // namespace haystack::tools
