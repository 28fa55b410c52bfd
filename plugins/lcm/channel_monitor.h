#pragma once

// What `haystack monitor` and `haystack replay` know of the traffic (docs/lcm.md): every
// channel's messages, bytes, rate and last time, the messages that could not be decoded, and the
// last needle state, planner progress and plan decoded.

#include <cstddef>
#include <deque>
#include <map>
#include <optional>
#include <string>

#include "haystack_msgs/needle_state_t.hpp"
#include "haystack_msgs/plan_progress_t.hpp"
#include "haystack_msgs/plan_result_t.hpp"
#include "plugins/lcm/message_check.h"

namespace haystack::lcmio {

/// Text from the network made safe to print: control bytes (a terminal's escapes) become '?'.
std::string printable(const std::string& text);

class ChannelMonitor {
 public:
  struct Channel {
    MessageType type = MessageType::kUnknown;  // of its last decodable message
    bool ours = false;                         // on our prefix, or holding one of our types
    long messages = 0;
    long bytes = 0;
    long undecodable = 0;      // ours but not decodable (truncated, garbage, oversized)
    std::string last_problem;  // why the last of them was not
    std::size_t last_size = 0;
    double first = 0, last = 0;  // s, when the first and the last message came
    std::deque<double> recent;   // when the messages of the last kRateWindow seconds came
  };
  struct Surface {
    int kind = 0;  // surface_init_t::KIND_*
    int vertices = 0, triangles = 0;
    long updates = 0;
    double time = 0;  // s, simulated time of its last update
  };
  static constexpr double kRateWindow = 2.0;  // s

  /// `prefix`: our channels' prefix; messages on it that are not of our types count as
  /// undecodable.
  explicit ChannelMonitor(std::string prefix = "HAYSTACK_") : prefix_(std::move(prefix)) {}

  /// One message, received at `now` (s, any steady clock).
  void receive(const std::string& channel, const void* data, std::size_t size, double now);

  const std::map<std::string, Channel>& channels() const { return channels_; }
  /// Messages a second over the last kRateWindow seconds.
  double rate(const Channel& c, double now) const;
  /// Whether a channel that had a rate went silent: nothing for 5 of its mean intervals and at
  /// least `min_silence` seconds.
  bool stalled(const Channel& c, double now, double min_silence = 1.0) const;
  long messages() const { return messages_; }
  long undecodable() const { return undecodable_; }

  const std::optional<haystack_msgs::needle_state_t>& needle() const { return needle_; }
  const std::optional<haystack_msgs::plan_progress_t>& progress() const { return progress_; }
  const std::optional<haystack_msgs::plan_result_t>& result() const { return result_; }
  const std::map<std::string, Surface>& surfaces() const { return surfaces_; }

  /// The live view: a table of the channels, the needle, the planner, stalls and decoding
  /// problems; `width` columns.
  std::string view(double now, int width = 100) const;

 private:
  std::string prefix_;
  std::map<std::string, Channel> channels_;
  long messages_ = 0;
  long undecodable_ = 0;
  std::optional<haystack_msgs::needle_state_t> needle_;
  std::optional<haystack_msgs::plan_progress_t> progress_;
  std::optional<haystack_msgs::plan_result_t> result_;
  std::map<std::string, Surface> surfaces_;
};

}  // namespace haystack::lcmio
