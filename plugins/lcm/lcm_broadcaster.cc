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
    : url_(url.empty() ? defaultLcmUrl() : url),
      lcm_(openLcm(url_)),
      is_file_(url_.rfind("file://", 0) == 0),
      pace_(bytes_per_second),
      capacity_(capacity) {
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
    if (delivery == Delivery::kLatest) {
      // The older state goes; the newer one queues behind what was sent after it (an init of the
      // same surface must not overtake its newer positions).
      for (auto p = queue_.begin(); p != queue_.end(); ++p)
        if (p->delivery == Delivery::kLatest && p->key == key) {
          queue_.erase(p);
          ++stats_.replaced;
          break;
        }
    }
    if (queue_.size() >= capacity_) {
      ++stats_.dropped;
      return;
    }
    queue_.push_back({channel, key, delivery, std::move(encode)});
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
      // This message goes when the previous ones' share of the bandwidth is over; stopping
      // cuts the wait short.
      lock.lock();
      if (wake_.wait_until(lock, next_send, [this] { return stop_; })) {
        busy_ = false;
        break;
      }
      lock.unlock();
      // At most 10 s for one message: a pace of a few bytes a second cannot overflow the clock.
      const double share = std::min(10.0, static_cast<double>(bytes.size()) / pace_);
      next_send = std::max(next_send, std::chrono::steady_clock::now()) +
                  std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                      std::chrono::duration<double>(share));
    }
    start = std::chrono::steady_clock::now();
    bool published = false;
    if (encoded) {
      // LCM's file provider writes an event in several calls, unguarded: one writer at a time
      // for every broadcaster of the process (udpm and memq lock on their own).
      static std::mutex file_writes;
      std::unique_lock<std::mutex> file_lock(file_writes, std::defer_lock);
      if (is_file_) file_lock.lock();
      published =
          lcm_->publish(next.channel, bytes.data(), static_cast<unsigned int>(bytes.size())) == 0;
    }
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
