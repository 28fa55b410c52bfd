#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>

#include "tools/haystack/commands.h"

namespace haystack::tools {

namespace {

/// A check that `text` is a whole finite number and `accept` holds for it; `wanted` says what.
CLI::Validator numberCheck(bool (*accept)(double), const std::string& wanted) {
  return CLI::Validator(
      [accept, wanted](std::string& text) -> std::string {
        const char* begin = text.c_str();
        char* end = nullptr;
        errno = 0;
        const double value = std::strtod(begin, &end);
        if (end == begin || *end != '\0' || errno == ERANGE || !std::isfinite(value) ||
            !accept(value))
          return "expected " + wanted + ", got \"" + text + "\"";
        return "";
      },
      "NUMBER");
}

}  // namespace

const CLI::Validator kNonNegativeNumber =
    numberCheck([](double v) { return v >= 0; }, "a number >= 0");
const CLI::Validator kPositiveNumber = numberCheck([](double v) { return v > 0; }, "a number > 0");

}  // namespace haystack::tools
