#include "framework/thread_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

namespace haystack {
namespace {

TEST(ThreadPoolTest, RunsEveryTaskOnceOnAtMostItsThreads) {
  ThreadPool pool(2);
  EXPECT_EQ(pool.size(), 2);
  std::vector<int> done(100, 0);
  std::mutex mutex;
  std::set<std::thread::id> threads;
  std::vector<std::function<void()>> tasks;
  for (int i = 0; i < 100; ++i)
    tasks.emplace_back([&, i] {
      ++done[i];
      std::lock_guard<std::mutex> lock(mutex);
      threads.insert(std::this_thread::get_id());
    });
  pool.run(tasks);
  for (int d : done) EXPECT_EQ(d, 1);
  EXPECT_LE(threads.size(), 2u);
}

TEST(ThreadPoolTest, NestedBatchesFinishWithoutMoreThreadsThanThePool) {
  // Two outer tasks (two candidate simulations) each run an inner batch (a step's per-object
  // work): no deadlock, and never more than two tasks at once.
  ThreadPool pool(2);
  std::atomic<int> running{0}, most{0}, inner_done{0};
  auto enter = [&] {
    const int now = ++running;
    int seen = most.load();
    while (now > seen && !most.compare_exchange_weak(seen, now)) {
    }
  };
  std::vector<std::function<void()>> outer;
  for (int o = 0; o < 4; ++o)
    outer.emplace_back([&] {
      std::vector<std::function<void()>> inner;
      for (int i = 0; i < 3; ++i)
        inner.emplace_back([&] {
          enter();
          std::this_thread::sleep_for(std::chrono::milliseconds(2));
          ++inner_done;
          --running;
        });
      pool.run(inner);
    });
  pool.run(outer);
  EXPECT_EQ(inner_done.load(), 12);
  EXPECT_LE(most.load(), 2);
}

TEST(ThreadPoolTest, RethrowsTheFirstErrorInTaskOrderAfterEveryTaskRan) {
  ThreadPool pool(2);
  std::atomic<int> ran{0};
  std::vector<std::function<void()>> tasks;
  for (int i = 0; i < 6; ++i)
    tasks.emplace_back([&, i] {
      ++ran;
      if (i == 2) throw std::runtime_error("task 2");
      if (i == 4) throw std::runtime_error("task 4");
    });
  try {
    pool.run(tasks);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "task 2");
  }
  EXPECT_EQ(ran.load(), 6);
}

TEST(ThreadPoolTest, WithoutAPoolTasksRunInOrderOnTheCaller) {
  std::vector<int> order;
  std::vector<std::function<void()>> tasks;
  for (int i = 0; i < 5; ++i) tasks.emplace_back([&, i] { order.push_back(i); });
  runTasks(nullptr, tasks);
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3, 4}));
}

}  // namespace
}  // namespace haystack
