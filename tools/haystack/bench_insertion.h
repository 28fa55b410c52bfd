#pragma once

#include <string>

namespace haystack::tools {

struct InsertionBenchOptions {
  std::string scene;
  int max_steps = 1000;
  bool convergence = true;  // rerun at dt/2
  int trace_every = 0;      // print the state every this many steps (0: never)
};

/// Runs one insertion until the scene's NeedleInsertionController stops; prints the figures.
int benchInsertion(const InsertionBenchOptions& options);

}  // namespace haystack::tools
