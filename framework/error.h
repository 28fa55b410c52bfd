#pragma once

#include <stdexcept>
#include <string>

namespace haystack {

/// An error in what the user gave: a scene file, a mesh, a command-line argument, a message.
/// The message is complete and user-facing, typically `file:line: error: ...` (one or more lines).
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Aborts with a message when an internal invariant does not hold. Stays on in release builds:
/// use it where the check is cheap next to the work it guards.
[[noreturn]] void abortWithMessage(const char* file, int line, const char* condition,
                                   const std::string& message);

}  // namespace haystack

#define HAYSTACK_ASSERT(condition, message)                                    \
  do {                                                                         \
    if (!(condition)) {                                                        \
      ::haystack::abortWithMessage(__FILE__, __LINE__, #condition, (message)); \
    }                                                                          \
  } while (false)
