#pragma once

#include <exception>
#include <functional>
#include <thread>
#include <vector>

namespace haystack {

/// Runs independent tasks, on threads of their own when `parallel` (the last one on the calling
/// thread) or one after the other in order otherwise, and returns when all are done. An
/// exception thrown by a task is rethrown here (the first one, in task order) after every task
/// has finished. The tasks must not touch the same data: the caller combines their results.
inline void runTasks(const std::vector<std::function<void()>>& tasks, bool parallel) {
  if (!parallel || tasks.size() < 2) {
    for (const auto& task : tasks) task();
    return;
  }
  std::vector<std::exception_ptr> errors(tasks.size());
  std::vector<std::thread> threads;
  threads.reserve(tasks.size() - 1);
  auto guarded = [&](std::size_t i) {
    try {
      tasks[i]();
    } catch (...) {
      errors[i] = std::current_exception();
    }
  };
  for (std::size_t i = 0; i + 1 < tasks.size(); ++i) threads.emplace_back(guarded, i);
  guarded(tasks.size() - 1);
  for (auto& thread : threads) thread.join();
  for (const auto& error : errors)
    if (error) std::rethrow_exception(error);
}

}  // namespace haystack
