#include "framework/thread_pool.h"

#include <atomic>

namespace haystack {

struct ThreadPool::Batch {
  // Valid while the batch has tasks not finished: a thread that took the batch late reads only
  // `count` and `next` once every task has finished and run() has returned.
  const std::vector<std::function<void()>>* tasks = nullptr;
  std::size_t count = 0;
  std::atomic<std::size_t> next{0};  // the first task not yet started
  std::size_t finished = 0;          // guarded by done_mutex
  std::vector<std::exception_ptr> errors;
  std::mutex done_mutex;
  std::condition_variable done;
};

ThreadPool::ThreadPool(int threads) {
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  workers_.reserve(static_cast<std::size_t>(threads - 1));
  for (int i = 1; i < threads; ++i) workers_.emplace_back([this] { work(); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (auto& worker : workers_) worker.join();
}

bool ThreadPool::runOne(Batch& batch) {
  const std::size_t i = batch.next.fetch_add(1);
  if (i >= batch.count) return false;
  try {
    (*batch.tasks)[i]();
  } catch (...) {
    batch.errors[i] = std::current_exception();
  }
  {
    std::lock_guard<std::mutex> lock(batch.done_mutex);
    ++batch.finished;
  }
  batch.done.notify_all();
  return true;
}

void ThreadPool::work() {
  for (;;) {
    std::shared_ptr<Batch> batch;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      batch = queue_.front();
      // Every task of the front batch started: it leaves the queue.
      if (batch->next.load() + 1 >= batch->count) queue_.pop_front();
    }
    runOne(*batch);
  }
}

void ThreadPool::run(const std::vector<std::function<void()>>& tasks) {
  if (tasks.empty()) return;
  if (tasks.size() == 1 || workers_.empty()) {
    for (const auto& task : tasks) task();  // no one to share with (exceptions pass through)
    return;
  }
  auto batch = std::make_shared<Batch>();
  batch->tasks = &tasks;
  batch->count = tasks.size();
  batch->errors.resize(tasks.size());
  {
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.push_back(batch);
  }
  wake_.notify_all();
  while (runOne(*batch)) {
  }
  {
    // The caller has run out of tasks to start: drop the batch from the queue if it is still
    // there, then wait for the tasks other threads are running.
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = queue_.begin(); it != queue_.end(); ++it)
      if (*it == batch) {
        queue_.erase(it);
        break;
      }
  }
  std::unique_lock<std::mutex> lock(batch->done_mutex);
  batch->done.wait(lock, [&] { return batch->finished == tasks.size(); });
  for (const auto& error : batch->errors)
    if (error) std::rethrow_exception(error);
}

void runTasks(ThreadPool* pool, const std::vector<std::function<void()>>& tasks) {
  if (pool) {
    pool->run(tasks);
    return;
  }
  for (const auto& task : tasks) task();
}

}  // namespace haystack
