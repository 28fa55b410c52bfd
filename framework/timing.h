#pragma once

#include <chrono>
#include <map>
#include <mutex>
#include <string>

namespace haystack {

/// Wall time spent in named phases of a scene's steps (assembly, factorisation, solve, ...),
/// summed over calls, for benchmarks and run summaries. One per scene instance.
class TimingStats {
 public:
  struct Entry {
    double seconds = 0;
    long calls = 0;
  };
  void add(const std::string& phase, double seconds) {
    std::lock_guard<std::mutex> lock(mutex_);
    Entry& e = entries_[phase];
    e.seconds += seconds;
    ++e.calls;
  }
  std::map<std::string, Entry> entries() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return entries_;
  }
  void clear() {
    std::lock_guard<std::mutex> lock(mutex_);
    entries_.clear();
  }

 private:
  mutable std::mutex mutex_;
  std::map<std::string, Entry> entries_;
};

/// Adds the time from construction to destruction to a phase.
class ScopedTiming {
 public:
  ScopedTiming(TimingStats& stats, const char* phase)
      : stats_(stats), phase_(phase), start_(std::chrono::steady_clock::now()) {}
  ~ScopedTiming() {
    stats_.add(phase_,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count());
  }
  ScopedTiming(const ScopedTiming&) = delete;
  ScopedTiming& operator=(const ScopedTiming&) = delete;

 private:
  TimingStats& stats_;
  const char* phase_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace haystack
