#pragma once

#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace haystack {

/// A fixed set of worker threads that runs batches of independent tasks, made once by the caller
/// (a command's `--threads N`) and shared by everything that runs in parallel: a planner's scene
/// instances (one candidate simulation per task) and, inside a step, an animation loop's
/// per-object work (FreeMotionAnimationLoop's parallelODESolving). No thread is created per
/// batch or per step.
///
/// run() may be called from any thread, including from inside a task (nested batches): the
/// calling thread works on its own batch too, and waits only for tasks of its batch that other
/// threads have started, so nested batches never deadlock and never put more threads to work
/// than the pool has. When every worker is busy with outer tasks (two candidates simulated at
/// once on two threads), an inner batch simply runs on the thread that asked for it.
class ThreadPool {
 public:
  /// `threads` >= 1 threads in all: the calling thread of run() counts as one, so threads - 1
  /// workers are started. 0 means std::thread::hardware_concurrency().
  explicit ThreadPool(int threads = 0);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  /// How many tasks can run at once (the workers and the caller).
  int size() const { return static_cast<int>(workers_.size()) + 1; }

  /// Runs every task and returns when all have finished. Tasks must not touch the same data; the
  /// order in which they run is not specified. An exception thrown by a task is rethrown here
  /// (the first one in task order) after every task has finished.
  void run(const std::vector<std::function<void()>>& tasks);

 private:
  struct Batch;
  void work();
  /// Runs one not yet started task of `batch`; false when none is left.
  static bool runOne(Batch& batch);

  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::shared_ptr<Batch>> queue_;  // batches with tasks not yet started
  bool stopping_ = false;
  std::vector<std::thread> workers_;
};

/// Runs tasks on `pool` when there is one, else one after the other on this thread.
void runTasks(ThreadPool* pool, const std::vector<std::function<void()>>& tasks);

}  // namespace haystack
