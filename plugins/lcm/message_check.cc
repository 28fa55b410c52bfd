#include "plugins/lcm/message_check.h"

#include <map>
#include <vector>

#include "haystack_msgs/needle_state_t.hpp"
#include "haystack_msgs/plan_progress_t.hpp"
#include "haystack_msgs/plan_result_t.hpp"
#include "haystack_msgs/surface_init_t.hpp"
#include "haystack_msgs/surface_update_t.hpp"

namespace haystack::lcmio {

namespace {

// The wire layout of each type, as written in plugins/lcm/types/*.lcm (a test encodes every
// type with lcm-gen's code and walks it, so the two cannot drift apart).
enum class Kind { kByte, kInt32, kInt64, kFloat, kDouble, kString, kStruct };
struct Layout;
struct Field {
  Kind kind;
  const char* name;
  const char* count = nullptr;  // the int32 field giving the outer dimension, if any
  int fixed = 1;                // the product of the fixed dimensions
  const Layout* nested = nullptr;
};
struct Layout {
  std::vector<Field> fields;
};

const Layout kNeedleTissue{{
    {Kind::kString, "name"},
    {Kind::kString, "tissue"},
    {Kind::kByte, "punctured"},
    {Kind::kByte, "tip_outside"},
    {Kind::kByte, "in_contact"},
    {Kind::kInt32, "shaft_points"},
    {Kind::kDouble, "contact_force"},
    {Kind::kDouble, "cutting_force"},
    {Kind::kDouble, "axial_force"},
    {Kind::kDouble, "needle_force", nullptr, 3},
}};
const Layout kNeedleState{{
    {Kind::kInt64, "utime"},
    {Kind::kInt64, "step"},
    {Kind::kDouble, "time"},
    {Kind::kString, "scene"},
    {Kind::kInt32, "num_frames"},
    {Kind::kDouble, "position", "num_frames", 3},
    {Kind::kDouble, "orientation", "num_frames", 4},
    {Kind::kDouble, "tip", nullptr, 3},
    {Kind::kDouble, "tip_direction", nullptr, 3},
    {Kind::kDouble, "depth"},
    {Kind::kDouble, "max_depth"},
    {Kind::kByte, "status"},
    {Kind::kString, "status_name"},
    {Kind::kByte, "entered_target"},
    {Kind::kByte, "has_target"},
    {Kind::kDouble, "target_centre", nullptr, 3},
    {Kind::kDouble, "tip_to_target"},
    {Kind::kInt32, "num_tissues"},
    {Kind::kStruct, "tissues", "num_tissues", 1, &kNeedleTissue},
    {Kind::kInt32, "solver_iterations"},
    {Kind::kDouble, "solver_error"},
    {Kind::kByte, "solver_converged"},
}};
const Layout kSurfaceInit{{
    {Kind::kInt64, "utime"},
    {Kind::kString, "name"},
    {Kind::kByte, "kind"},
    {Kind::kInt32, "num_vertices"},
    {Kind::kDouble, "position", "num_vertices", 3},
    {Kind::kInt32, "num_triangles"},
    {Kind::kInt32, "triangles", "num_triangles", 3},
}};
const Layout kSurfaceUpdate{{
    {Kind::kInt64, "utime"},
    {Kind::kInt64, "step"},
    {Kind::kDouble, "time"},
    {Kind::kString, "name"},
    {Kind::kInt32, "num_vertices"},
    {Kind::kInt32, "num_values"},
    {Kind::kFloat, "position", "num_values", 1},
}};
const Layout kPlanCandidate{{
    {Kind::kInt32, "index"},
    {Kind::kString, "phase"},
    {Kind::kInt32, "iteration"},
    {Kind::kDouble, "entry", nullptr, 3},
    {Kind::kDouble, "direction", nullptr, 3},
    {Kind::kDouble, "depth"},
    {Kind::kDouble, "azimuth"},
    {Kind::kDouble, "tilt"},
    {Kind::kDouble, "f"},
    {Kind::kDouble, "f_vessels"},
    {Kind::kDouble, "f_bones"},
    {Kind::kDouble, "f_ablation"},
    {Kind::kDouble, "f_depth"},
    {Kind::kString, "outcome"},
    {Kind::kString, "reason"},
    {Kind::kDouble, "distance_to_centre"},
    {Kind::kDouble, "tip", nullptr, 3},
    {Kind::kDouble, "target_centre_after", nullptr, 3},
    {Kind::kInt32, "steps"},
    {Kind::kDouble, "simulation_seconds"},
    {Kind::kInt32, "num_needle_points"},
    {Kind::kDouble, "needle", "num_needle_points", 3},
}};
const Layout kPlanProgress{{
    {Kind::kInt64, "utime"},
    {Kind::kString, "scene"},
    {Kind::kString, "dataset"},
    {Kind::kString, "method"},
    {Kind::kString, "phase"},
    {Kind::kInt32, "iteration"},
    {Kind::kInt32, "simulations"},
    {Kind::kInt32, "budget"},
    {Kind::kDouble, "elapsed"},
    {Kind::kDouble, "best_f"},
    {Kind::kByte, "has_candidate"},
    {Kind::kStruct, "candidate", nullptr, 1, &kPlanCandidate},
}};
const Layout kPlanResult{{
    {Kind::kInt64, "utime"},
    {Kind::kString, "scene"},
    {Kind::kString, "dataset"},
    {Kind::kString, "method"},
    {Kind::kStruct, "static_plan", nullptr, 1, &kPlanCandidate},
    {Kind::kStruct, "best", nullptr, 1, &kPlanCandidate},
    {Kind::kInt32, "simulations"},
    {Kind::kDouble, "seconds"},
    {Kind::kString, "stop_reason"},
}};

std::size_t scalarBytes(Kind kind) {
  switch (kind) {
    case Kind::kByte:
      return 1;
    case Kind::kInt32:
    case Kind::kFloat:
      return 4;
    case Kind::kInt64:
    case Kind::kDouble:
      return 8;
    default:
      return 0;
  }
}

/// Walks `layout` from `pos`; "" and `pos` past it, or the problem.
class Walker {
 public:
  Walker(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  std::string walk(const Layout& layout, const std::string& where) {
    std::map<std::string, std::int32_t> counts;
    for (const Field& f : layout.fields) {
      const std::string name = where + f.name;
      std::int64_t elements = f.fixed;
      if (f.count) {
        const std::int32_t n = counts[f.count];
        if (n < 0) return "negative length " + std::to_string(n) + " in " + where + f.count;
        elements *= n;
      }
      if (f.kind == Kind::kString || f.kind == Kind::kStruct) {
        for (std::int64_t e = 0; e < elements; ++e) {
          std::string problem;
          if (f.kind == Kind::kString) {
            problem = string(name);
          } else {
            problem =
                walk(*f.nested, name + (elements > 1 || f.count ? "[" + std::to_string(e) + "]."
                                                                : std::string(".")));
          }
          if (!problem.empty()) return problem;
        }
        continue;
      }
      const std::size_t bytes = scalarBytes(f.kind);
      // Checked before multiplying: a length may be up to 2^31.
      if (elements > 0 && static_cast<std::size_t>(elements) > (size_ - pos_) / bytes)
        return "truncated: " + name + " needs " + std::to_string(elements * bytes) +
               " bytes at byte " + std::to_string(pos_) + ", " + std::to_string(size_ - pos_) +
               " left";
      if (f.kind == Kind::kInt32 && !f.count && f.fixed == 1)
        counts[f.name] = readInt32();
      else
        pos_ += static_cast<std::size_t>(elements) * bytes;
    }
    return "";
  }

  std::size_t position() const { return pos_; }
  void skip(std::size_t n) { pos_ += n; }

 private:
  std::int32_t readInt32() {
    const std::uint32_t v = (std::uint32_t(data_[pos_]) << 24) |
                            (std::uint32_t(data_[pos_ + 1]) << 16) |
                            (std::uint32_t(data_[pos_ + 2]) << 8) | std::uint32_t(data_[pos_ + 3]);
    pos_ += 4;
    return static_cast<std::int32_t>(v);
  }
  std::string string(const std::string& name) {
    if (size_ - pos_ < 4)
      return "truncated: length of " + name + " at byte " + std::to_string(pos_);
    const std::int32_t length = readInt32();  // with the terminating zero
    if (length < 1) return "string length " + std::to_string(length) + " in " + name;
    if (static_cast<std::size_t>(length) > size_ - pos_)
      return "truncated: " + name + " needs " + std::to_string(length) + " bytes at byte " +
             std::to_string(pos_) + ", " + std::to_string(size_ - pos_) + " left";
    if (data_[pos_ + static_cast<std::size_t>(length) - 1] != 0)
      return "string " + name + " not terminated";
    pos_ += static_cast<std::size_t>(length);
    return "";
  }

  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

const Layout* layoutOf(MessageType type) {
  switch (type) {
    case MessageType::kNeedleState:
      return &kNeedleState;
    case MessageType::kSurfaceInit:
      return &kSurfaceInit;
    case MessageType::kSurfaceUpdate:
      return &kSurfaceUpdate;
    case MessageType::kPlanProgress:
      return &kPlanProgress;
    case MessageType::kPlanResult:
      return &kPlanResult;
    default:
      return nullptr;
  }
}

std::int64_t fingerprintOf(MessageType type) {
  switch (type) {
    case MessageType::kNeedleState:
      return haystack_msgs::needle_state_t::getHash();
    case MessageType::kSurfaceInit:
      return haystack_msgs::surface_init_t::getHash();
    case MessageType::kSurfaceUpdate:
      return haystack_msgs::surface_update_t::getHash();
    case MessageType::kPlanProgress:
      return haystack_msgs::plan_progress_t::getHash();
    case MessageType::kPlanResult:
      return haystack_msgs::plan_result_t::getHash();
    default:
      return 0;
  }
}

std::int64_t readFingerprint(const void* data) {
  const auto* b = static_cast<const std::uint8_t*>(data);
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v = (v << 8) | b[i];
  return static_cast<std::int64_t>(v);
}

constexpr MessageType kTypes[] = {MessageType::kNeedleState, MessageType::kSurfaceInit,
                                  MessageType::kSurfaceUpdate, MessageType::kPlanProgress,
                                  MessageType::kPlanResult};

}  // namespace

MessageType messageType(const void* data, std::size_t size) {
  if (size < 8) return MessageType::kUnknown;
  const std::int64_t fingerprint = readFingerprint(data);
  for (MessageType t : kTypes)
    if (fingerprintOf(t) == fingerprint) return t;
  return MessageType::kUnknown;
}

const char* messageTypeName(MessageType type) {
  switch (type) {
    case MessageType::kNeedleState:
      return "needle_state_t";
    case MessageType::kSurfaceInit:
      return "surface_init_t";
    case MessageType::kSurfaceUpdate:
      return "surface_update_t";
    case MessageType::kPlanProgress:
      return "plan_progress_t";
    case MessageType::kPlanResult:
      return "plan_result_t";
    default:
      return "";
  }
}

std::string checkMessage(MessageType type, const void* data, std::size_t size) {
  const Layout* layout = layoutOf(type);
  if (!layout) return "not one of haystack_msgs' types";
  if (size < 8) return "truncated: " + std::to_string(size) + " bytes, no fingerprint";
  if (size > kMaxMessageBytes)
    return "oversized: " + std::to_string(size) + " bytes (decoded up to " +
           std::to_string(kMaxMessageBytes >> 20) + " MB)";
  if (readFingerprint(data) != fingerprintOf(type))
    return std::string("fingerprint is not ") + messageTypeName(type) + "'s";
  Walker walker(static_cast<const std::uint8_t*>(data), size);
  walker.skip(8);
  if (std::string problem = walker.walk(*layout, ""); !problem.empty()) return problem;
  if (walker.position() != size)
    return std::to_string(size - walker.position()) + " bytes after the end of the message";
  return "";
}

}  // namespace haystack::lcmio
