#pragma once

// Telling our messages apart and decoding them safely (docs/lcm.md). A message starts with its
// type's 64-bit fingerprint; lcm-gen's decoders then trust every array length they read (a
// garbage length makes them allocate gigabytes), so a message is first walked against its
// type's layout: every length non-negative and within the bytes that follow, nothing left over.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace haystack::lcmio {

/// The top-level types of haystack_msgs (nested ones are never sent alone).
enum class MessageType {
  kUnknown,
  kNeedleState,    // needle_state_t
  kSurfaceInit,    // surface_init_t
  kSurfaceUpdate,  // surface_update_t
  kPlanProgress,   // plan_progress_t
  kPlanResult,     // plan_result_t
};

/// Which of our types the message's fingerprint names (kUnknown: not ours, or under 8 bytes).
MessageType messageType(const void* data, std::size_t size);
/// "needle_state_t", ...; "" for kUnknown.
const char* messageTypeName(MessageType type);

/// The largest message decoded (decoding takes up to 5 times its size in memory).
inline constexpr std::size_t kMaxMessageBytes = 64u << 20;

/// "" when `data` is one whole message of `type`, else what is wrong ("truncated: ...",
/// "negative length ...", "N bytes after the end", "fingerprint of ...", "oversized: ...").
std::string checkMessage(MessageType type, const void* data, std::size_t size);

/// Decodes a message of lcm-gen type Message after checkMessage(); empty with `problem` set when
/// the bytes are not one.
template <class Message>
std::optional<Message> decodeMessage(MessageType type, const void* data, std::size_t size,
                                     std::string& problem) {
  problem = checkMessage(type, data, size);
  if (!problem.empty()) return std::nullopt;
  Message message;
  const int n = message.decode(data, 0, static_cast<int>(size));
  if (n != static_cast<int>(size)) {
    problem = "lcm-gen's decoder refused it";
    return std::nullopt;
  }
  return message;
}

}  // namespace haystack::lcmio
