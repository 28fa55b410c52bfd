#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <random>

namespace haystack::tools::phantom {

/// Reproducible random numbers: std::mt19937's output is fixed by the standard, but the std::
/// distributions are not (they differ between standard libraries), so these are written here.
class Random {
 public:
  explicit Random(std::uint32_t seed) : engine_(seed) {}
  /// Uniform in [0, 1), 53 random bits.
  double uniform() {
    const std::uint64_t a = engine_() >> 5, b = engine_() >> 6;
    return (double(a) * 67108864.0 + double(b)) / 9007199254740992.0;
  }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform in {0, ..., n - 1}, n > 0.
  std::size_t index(std::size_t n) {
    return std::min(n - 1, static_cast<std::size_t>(uniform() * double(n)));
  }

 private:
  std::mt19937 engine_;
};

}  // namespace haystack::tools::phantom
