#pragma once

#include <string>

#include "framework/factory.h"

namespace haystack::tools {

struct InsertionBenchOptions {
  std::string scene;
  int max_steps = 1000;
  bool convergence = true;  // rerun at dt/2
  int trace_every = 0;      // print the state every this many steps (0: never)
  int threads = 0;          // threads for the work inside a step (0: one per core)
};

/// Runs one insertion until the scene's NeedleInsertionController stops; prints the figures.
int benchInsertion(const InsertionBenchOptions& options, const Factory& factory);

}  // namespace haystack::tools
