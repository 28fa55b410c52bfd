#include "plugins/lcm/channel_monitor.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "haystack_msgs/surface_init_t.hpp"
#include "haystack_msgs/surface_update_t.hpp"

namespace haystack::lcmio {

namespace {

std::string format(const char* pattern, double a) {
  char text[64];
  std::snprintf(text, sizeof(text), pattern, a);
  return text;
}

std::string bytesText(double bytes) {
  if (bytes >= 1e6) return format("%.1f MB", bytes / 1e6);
  if (bytes >= 1e3) return format("%.1f kB", bytes / 1e3);
  return format("%.0f B", bytes);
}

std::string fit(const std::string& raw, std::size_t width) {
  const std::string text = printable(raw);
  if (text.size() <= width) return text + std::string(width - text.size(), ' ');
  return text.substr(0, width - 1) + "~";
}

}  // namespace

std::string printable(const std::string& text) {
  std::string out = text;
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F) c = '?';
  return out;
}

void ChannelMonitor::receive(const std::string& channel, const void* data, std::size_t size,
                             double now) {
  Channel& c = channels_[channel];
  ++messages_;
  if (c.messages == 0) c.first = now;
  ++c.messages;
  c.bytes += static_cast<long>(size);
  c.last = now;
  c.last_size = size;
  c.recent.push_back(now);
  while (!c.recent.empty() && c.recent.front() < now - kRateWindow) c.recent.pop_front();

  const MessageType type = messageType(data, size);
  const bool on_prefix = !prefix_.empty() && channel.rfind(prefix_, 0) == 0;
  if (type == MessageType::kUnknown) {
    if (on_prefix) {
      c.ours = true;
      ++c.undecodable;
      ++undecodable_;
      c.last_problem = size < 8 ? "under 8 bytes: no fingerprint"
                                : "fingerprint of none of haystack_msgs' types";
    }
    return;
  }
  c.ours = true;
  std::string problem;
  auto refuse = [&] {
    ++c.undecodable;
    ++undecodable_;
    c.last_problem = problem;
  };
  switch (type) {
    case MessageType::kNeedleState:
      if (auto m = decodeMessage<haystack_msgs::needle_state_t>(type, data, size, problem))
        needle_ = std::move(*m);
      else
        return refuse();
      break;
    case MessageType::kPlanProgress:
      if (auto m = decodeMessage<haystack_msgs::plan_progress_t>(type, data, size, problem))
        progress_ = std::move(*m);
      else
        return refuse();
      break;
    case MessageType::kPlanResult:
      if (auto m = decodeMessage<haystack_msgs::plan_result_t>(type, data, size, problem))
        result_ = std::move(*m);
      else
        return refuse();
      break;
    case MessageType::kSurfaceInit:
      if (auto m = decodeMessage<haystack_msgs::surface_init_t>(type, data, size, problem)) {
        Surface& s = surfaces_[m->name];
        s.kind = m->kind;
        s.vertices = m->num_vertices;
        s.triangles = m->num_triangles;
      } else {
        return refuse();
      }
      break;
    case MessageType::kSurfaceUpdate:
      if (auto m = decodeMessage<haystack_msgs::surface_update_t>(type, data, size, problem)) {
        Surface& s = surfaces_[m->name];
        ++s.updates;
        s.time = m->time;
        if (s.vertices == 0) s.vertices = m->num_vertices;
      } else {
        return refuse();
      }
      break;
    default:
      break;
  }
  c.type = type;
}

double ChannelMonitor::rate(const Channel& c, double now) const {
  long n = 0;
  for (double t : c.recent)
    if (t >= now - kRateWindow) ++n;
  const double span = std::min(kRateWindow, std::max(now - c.first, 1e-3));
  return n / span;
}

bool ChannelMonitor::stalled(const Channel& c, double now, double min_silence) const {
  if (c.messages < 3) return false;
  const double mean_interval = (c.last - c.first) / static_cast<double>(c.messages - 1);
  const double silence = now - c.last;
  return silence > std::max(min_silence, 5 * mean_interval);
}

std::string ChannelMonitor::view(double now, int width) const {
  std::ostringstream out;
  const std::size_t name_width = std::max<std::size_t>(
      16, std::min<std::size_t>(40, static_cast<std::size_t>(std::max(width - 62, 16))));
  out << fit("CHANNEL", name_width) << " " << fit("TYPE", 17) << "  RATE Hz      SIZE    MESSAGES"
      << "   LAST\n";
  for (const auto& [name, c] : channels_) {
    char line[160];
    std::snprintf(line, sizeof(line), " %8.1f %9s %11ld %6.1f s ago", rate(c, now),
                  bytesText(static_cast<double>(c.last_size)).c_str(), c.messages, now - c.last);
    out << fit(name, name_width) << " "
        << fit(c.type != MessageType::kUnknown ? messageTypeName(c.type)
                                               : (c.ours ? "(undecodable)" : "(not ours)"),
               17)
        << line;
    if (stalled(c, now)) out << "  STALLED";
    out << "\n";
  }
  if (channels_.empty()) out << "(no message yet)\n";
  if (needle_) {
    const auto& n = *needle_;
    char line[256];
    std::snprintf(line, sizeof(line), "needle  t %.3f s, step %lld: depth %.1f of %.1f mm, %s",
                  n.time, static_cast<long long>(n.step), 1e3 * n.depth, 1e3 * n.max_depth,
                  n.status_name.c_str());
    out << "\n" << line;
    if (n.has_target) out << format(", tip to target centre %.1f mm", 1e3 * n.tip_to_target);
    if (n.entered_target) out << ", target entered";
    out << "\n";
    std::string punctured;
    for (const auto& t : n.tissues)
      if (t.punctured) punctured += " " + printable(t.tissue);
    out << "        punctured:" << (punctured.empty() ? " none" : punctured) << ", Gauss-Seidel "
        << n.solver_iterations << " sweeps" << (n.solver_converged ? "" : " (not converged)")
        << "\n";
  }
  if (!surfaces_.empty()) {
    out << "surfaces";
    for (const auto& [name, s] : surfaces_)
      out << " " << printable(name) << " (" << s.vertices << " v, " << s.updates << " updates)";
    out << "\n";
  }
  if (progress_) {
    const auto& p = *progress_;
    const int bar_width = 30;
    const double share =
        p.budget > 0 ? std::clamp(static_cast<double>(p.simulations) / p.budget, 0.0, 1.0) : 0;
    const int filled = static_cast<int>(std::lround(share * bar_width));
    char line[256];
    std::snprintf(line, sizeof(line),
                  "plan    %s %s, %s, iteration %d: [%s%s] %d of %d simulations, best f %.4f, "
                  "%.1f s",
                  printable(p.dataset).c_str(), printable(p.method).c_str(),
                  printable(p.phase).c_str(), p.iteration, std::string(filled, '#').c_str(),
                  std::string(bar_width - filled, '.').c_str(), p.simulations, p.budget, p.best_f,
                  p.elapsed);
    out << "\n" << line << "\n";
    if (p.has_candidate)
      out << "        last: " << printable(p.candidate.outcome) << format(", f %.4f", p.candidate.f)
          << format(", %.1f mm from the target centre", 1e3 * p.candidate.distance_to_centre)
          << "\n";
  }
  if (result_) {
    const auto& r = *result_;
    out << "plan done (" << printable(r.method) << "): " << printable(r.best.outcome)
        << format(", f %.4f", r.best.f) << ", " << r.simulations << " simulations"
        << format(", %.1f s", r.seconds) << "\n";
  }
  if (undecodable_ > 0) {
    out << "\n" << undecodable_ << " message(s) on our channels could not be decoded";
    for (const auto& [name, c] : channels_)
      if (c.undecodable > 0)
        out << "\n  " << printable(name) << ": " << c.undecodable << ", last: " << c.last_problem;
    out << "\n";
  }
  return out.str();
}

}  // namespace haystack::lcmio
