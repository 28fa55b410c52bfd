#pragma once

#include "framework/factory.h"

namespace haystack::lcmio {

/// Adds the LCM plugin's components (LCMPublisher) to `factory`.
void registerLcmComponents(Factory& factory);

}  // namespace haystack::lcmio
