#pragma once

#include <string>

#include "framework/factory.h"

namespace haystack::tools {

struct PublishBenchOptions {
  std::string scene;  // the insertion scene
  std::string url;    // LCM URL ("": the default)
  double rate = -1;   // Hz (-1: LCMPublisher's default)
  int max_steps = 400;
  int threads = 0;  // 0: one per core
};

/// The cost of broadcasting over LCM (docs/lcm.md): two instances of the scene stepped
/// alternately, one with an LCMPublisher, the same insertion; their step times, the difference,
/// and its breakdown (gathering on the step's thread, encoding and sending on the broadcaster's).
int benchPublish(const PublishBenchOptions& options, const Factory& factory);

}  // namespace haystack::tools
