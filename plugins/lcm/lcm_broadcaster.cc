#include "plugins/lcm/lcm_broadcaster.h"

#include <algorithm>

#include <lcm/lcm-cpp.hpp>

#include "plugins/lcm/lcm_connection.h"

namespace haystack::lcmio {

std::int64_t wallMicroseconds() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

LcmBroadcaster::LcmBroadcaster(const std::string& url, double bytes_per_second,
                               std::size_t capacity)
    : url_(url), lcm_(openLcm(url)), pace_(bytes_per_second), capacity_(capacity) {
  thread_ = std::thread([this] { run(); });
}

LcmBroadcaster::~LcmBroadcaster() {
  flush(1.0);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

void LcmBroadcaster::enqueue(const std::string& channel, const std::string& key, Delivery delivery,
                             Encoder encode) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.offered;
    bool placed = false;
    if (delivery == Delivery::kLatest) {
      for (auto& p : queue_)
        if (p.delivery == Delivery::kLatest && p.key == key) {
          p.encode = std::move(encode);  // keeps its place in the queue
          ++stats_.replaced;
          placed = true;
          break;
        }
    } else if (queue_.size() >= capacity_) {
      ++stats_.dropped;
      return;
    }
    if (!placed) queue_.push_back({channel, key, delivery, std::move(encode)});
  }
  wake_.notify_one();
}

void LcmBroadcaster::run() {
  std::vector<std::uint8_t> bytes;
  auto next_send = std::chrono::steady_clock::now();
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return stop_ || !queue_.empty(); });
    if (stop_) break;  // what flush() could not send in time is dropped
    Pending next = std::move(queue_.front());
    queue_.pop_front();
    busy_ = true;
    lock.unlock();
    auto start = std::chrono::steady_clock::now();
    const bool encoded = next.encode(bytes);
    double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (encoded && pace_ > 0) {
      // This message goes when the previous ones' share of the bandwidth is over.
      std::this_thread::sleep_until(next_send);
      next_send = std::max(next_send, std::chrono::steady_clock::now()) +
                  std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                      std::chrono::duration<double>(static_cast<double>(bytes.size()) / pace_));
    }
    start = std::chrono::steady_clock::now();
    const bool published = encoded && lcm_->publish(next.channel, bytes.data(),
                                                    static_cast<unsigned int>(bytes.size())) == 0;
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    lock.lock();
    busy_ = false;
    stats_.sending_seconds += seconds;
    if (published) {
      ++stats_.sent;
      stats_.bytes += static_cast<long>(bytes.size());
    } else {
      ++stats_.failed;
    }
    if (queue_.empty()) idle_.notify_all();
  }
  idle_.notify_all();
}

bool LcmBroadcaster::flush(double timeout_seconds) {
  std::unique_lock<std::mutex> lock(mutex_);
  return idle_.wait_for(lock, std::chrono::duration<double>(timeout_seconds),
                        [this] { return queue_.empty() && !busy_; });
}

LcmBroadcaster::Stats LcmBroadcaster::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

}  // namespace haystack::lcmio
