#pragma once

// Sending LCM messages off the caller's thread (docs/lcm.md): the caller hands over a message
// and returns at once; a thread of the broadcaster encodes and publishes it. A state channel keeps
// only its newest message while the thread is busy (a slow network costs the simulation nothing
// and drops stale states, counted); events queue theirs. The queue holds at most `capacity`
// messages: beyond, messages are dropped and counted (a network stalled for long).

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace lcm {
class LCM;
}

namespace haystack::lcmio {

class LcmBroadcaster {
 public:
  enum class Delivery {
    kLatest,  // a newer message on the channel replaces one not sent yet (states)
    kEvery,   // every message is sent, queued up to the capacity (events, surface inits)
  };
  struct Stats {
    long offered = 0;            // messages handed over
    long sent = 0;               // published
    long replaced = 0;           // kLatest messages replaced by newer ones before they were sent
    long dropped = 0;            // kEvery messages dropped because the queue was full
    long failed = 0;             // encoding or publishing failed
    long bytes = 0;              // bytes published
    double sending_seconds = 0;  // the thread's time encoding and publishing (not pacing)
  };

  /// Opens `url` (openLcm: "" for the default) and starts the sending thread. Throws LcmError.
  /// `bytes_per_second` paces the sending: a burst (the surfaces' inits, 300 kB) sent at once
  /// overflows a receiver's socket buffer (Linux's default: 208 kB) before it is scheduled, and
  /// UDP drops what does not fit; spread over tens of milliseconds it arrives whole.
  explicit LcmBroadcaster(const std::string& url, double bytes_per_second = kDefaultPace,
                          std::size_t capacity = 1024);
  static constexpr double kDefaultPace = 10e6;  // bytes/s
  /// Sends what is still queued (for at most a second), then stops the thread.
  ~LcmBroadcaster();
  LcmBroadcaster(const LcmBroadcaster&) = delete;
  LcmBroadcaster& operator=(const LcmBroadcaster&) = delete;

  /// Hands `message` (an lcm-gen type) over for `channel`; never blocks on the network. With
  /// kLatest, `key` (default: the channel) says which waiting message it replaces: one channel
  /// may carry several states (a surface each).
  template <class Message>
  void send(const std::string& channel, Message message, Delivery delivery,
            const std::string& key = "") {
    auto held = std::make_shared<Message>(std::move(message));
    enqueue(channel, key.empty() ? channel : key, delivery,
            [held](std::vector<std::uint8_t>& bytes) {
              const int size = held->getEncodedSize();
              bytes.resize(static_cast<std::size_t>(size));
              return held->encode(bytes.data(), 0, size) == size;
            });
  }
  /// Waits until everything handed over was sent, at most `timeout_seconds`; false on timeout.
  bool flush(double timeout_seconds);
  Stats stats() const;
  const std::string& url() const { return url_; }
  double pace() const { return pace_; }

 private:
  using Encoder = std::function<bool(std::vector<std::uint8_t>&)>;
  struct Pending {
    std::string channel;
    std::string key;
    Delivery delivery;
    Encoder encode;
  };
  void enqueue(const std::string& channel, const std::string& key, Delivery delivery,
               Encoder encode);
  void run();

  std::string url_;
  std::shared_ptr<lcm::LCM> lcm_;
  bool is_file_;
  double pace_;
  std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable idle_;
  std::deque<Pending> queue_;
  bool busy_ = false;
  bool stop_ = false;
  Stats stats_;
  std::thread thread_;
};

/// Microseconds since 1970 on the wall clock (the utime of our messages).
std::int64_t wallMicroseconds();

}  // namespace haystack::lcmio
