// `haystack replay LOG`: what an LCM log (lcm-logger's) holds, channel by channel; with --vtk,
// the needle's axis and the surfaces over time as ParaView series; with --publish, the log sent
// again at its own pace (--speed) (docs/lcm.md).

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <thread>

#include <lcm/lcm-cpp.hpp>

#include "plugins/lcm/channel_monitor.h"
#include "plugins/lcm/lcm_connection.h"
#include "plugins/lcm/vtk_series_export.h"
#include "tools/haystack/commands.h"

namespace haystack::tools {

namespace {

struct ReplayCommand : Command {
  std::string log_file;
  std::string vtk_dir;
  std::string publish_url;
  bool publish = false;
  double speed = 1;
  std::string prefix = "HAYSTACK_";

  int run() override {
    lcm::LogFile log(log_file, "r");
    if (!log.good()) {
      std::cerr << "haystack replay: error: cannot read \"" << log_file << "\" as an LCM log\n";
      return 1;
    }
    std::unique_ptr<lcmio::VtkSeriesExport> vtk;
    if (!vtk_dir.empty()) {
      try {
        vtk = std::make_unique<lcmio::VtkSeriesExport>(vtk_dir);
      } catch (const std::exception& e) {
        std::cerr << "haystack replay: error: --vtk: " << e.what() << "\n";
        return 1;
      }
    }
    std::shared_ptr<lcm::LCM> out;
    if (publish) {
      try {
        out = lcmio::openLcm(publish_url);
      } catch (const lcmio::LcmError& e) {
        std::cerr << "haystack replay: error: --publish: " << e.what() << "\n";
        return 1;
      }
    }
    lcmio::ChannelMonitor channels(prefix);
    long events = 0;
    std::uintmax_t consumed = 0;  // bytes of the whole events read
    std::int64_t first = 0, last = 0;
    const auto wall_start = std::chrono::steady_clock::now();
    double paused = 0;  // s of the log's gaps skipped
    try {
      while (const lcm::LogEvent* event = log.readNextEvent()) {
        if (events == 0) first = event->timestamp;
        last = event->timestamp;
        ++events;
        // An event: sync word 4, number 8, timestamp 8, channel and data lengths 4 + 4, then both.
        consumed += 28 + event->channel.size() + static_cast<std::uintmax_t>(event->datalen);
        // In double: a garbage timestamp must not overflow a subtraction.
        const double t =
            1e-6 * (static_cast<double>(event->timestamp) - static_cast<double>(first));
        channels.receive(event->channel, event->data, static_cast<std::size_t>(event->datalen), t);
        if (vtk) vtk->add(event->channel, event->data, static_cast<std::size_t>(event->datalen));
        if (out) {
          if (speed > 0) {
            // The log's pace, each wait at most 10 s (a gap or a garbage time stamp).
            const double due = std::clamp(t / speed - paused, 0.0, 1e9);
            const double now =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start)
                    .count();
            if (due - now > 10.0) paused += due - now - 10.0;
            std::this_thread::sleep_for(
                std::chrono::duration<double>(std::clamp(due - now, 0.0, 10.0)));
          }
          out->publish(event->channel, event->data, static_cast<unsigned int>(event->datalen));
        }
      }
    } catch (const std::exception& e) {
      std::cerr << "haystack replay: error: " << log_file << ": " << e.what() << "\n";
      return 1;
    }
    // A log cut in the middle of an event reads as ending there: say how much was left.
    std::error_code failed;
    const auto size = std::filesystem::file_size(log_file, failed);
    if (!failed && events == 0 && size > 0) {
      std::cerr << "haystack replay: error: cannot read \"" << log_file
                << "\" as an LCM log: no event at its start\n";
      return 1;
    }
    const double span = 1e-6 * (static_cast<double>(last) - static_cast<double>(first));

    std::printf("haystack replay: %s: %ld events in %.2f s of recording, %ld undecodable\n",
                log_file.c_str(), events, span, channels.undecodable());
    if (!failed && consumed < size)
      std::printf("  the log ends with %ju bytes that are not a whole event (cut short?)\n",
                  size - consumed);
    std::printf("  %-32s %-17s %9s %11s %9s %12s\n", "channel", "type", "messages", "bytes",
                "rate Hz", "undecodable");
    for (const auto& [name, c] : channels.channels()) {
      const double rate = c.messages > 1 && c.last > c.first
                              ? static_cast<double>(c.messages - 1) / (c.last - c.first)
                              : 0.0;
      std::printf("  %-32s %-17s %9ld %11ld %9.1f %12ld\n", lcmio::printable(name).c_str(),
                  c.type != lcmio::MessageType::kUnknown ? lcmio::messageTypeName(c.type)
                  : c.ours                               ? "(undecodable)"
                                                         : "(not ours)",
                  c.messages, c.bytes, rate, c.undecodable);
      if (c.undecodable > 0)
        std::printf("      last problem: %s\n", lcmio::printable(c.last_problem).c_str());
    }
    if (const auto& n = channels.needle())
      std::printf("  needle at the end: t %.3f s, step %lld, depth %.1f mm, %s\n", n->time,
                  static_cast<long long>(n->step), 1e3 * n->depth,
                  lcmio::printable(n->status_name).c_str());
    if (const auto& r = channels.result())
      std::printf("  plan (%s): %s, f %.4f, %d simulations\n", lcmio::printable(r->method).c_str(),
                  lcmio::printable(r->best.outcome).c_str(), r->best.f, r->simulations);
    if (vtk) {
      int files = 0;
      try {
        files = vtk->finish();
      } catch (const std::exception& e) {
        std::cerr << "haystack replay: error: --vtk: " << e.what() << "\n";
        return 1;
      }
      std::printf("  wrote %d VTK files in %s:\n", files, vtk_dir.c_str());
      for (const auto& [stem, s] : vtk->series())
        std::printf("    %-32s %6zu frames (open %s.pvd in ParaView)\n", stem.c_str(),
                    s.files.size(), stem.c_str());
      if (vtk->badInits() > 0)
        std::printf("  %ld surface inits refused: a triangle names a vertex they do not have\n",
                    vtk->badInits());
      if (vtk->skippedUpdates() > 0)
        std::printf("  %ld surface updates skipped: no init of their surface came before them\n",
                    vtk->skippedUpdates());
    }
    if (out) std::printf("  republished %ld events\n", events);
    return 0;
  }
};

}  // namespace

std::unique_ptr<Command> addReplayCommand(CLI::App& app) {
  auto command = std::make_unique<ReplayCommand>();
  auto* sub = app.add_subcommand(
      "replay",
      "Read an LCM log (lcm-logger's): what it holds by channel; export the needle and the "
      "surfaces over time for ParaView (--vtk), or publish it again (--publish)");
  command->app = sub;
  sub->add_option("log", command->log_file, "the LCM log file")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--vtk", command->vtk_dir,
                  "write .vtu files and a .pvd series per needle and surface in this folder");
  auto* publish = sub->add_option("--publish", command->publish_url,
                                  "publish the log's events again on this LCM URL (\"\": the "
                                  "default URL)")
                      ->expected(0, 1);
  sub->add_option("--speed", command->speed,
                  "with --publish: times the log's pace (2: twice as fast; 0: as fast as "
                  "possible)")
      ->capture_default_str()
      ->check(kNonNegativeNumber);
  sub->add_option("--prefix", command->prefix,
                  "our channels' prefix: messages on it that are not ours count as undecodable")
      ->capture_default_str();
  sub->callback([command = command.get(), publish] { command->publish = publish->count() > 0; });
  return command;
}

}  // namespace haystack::tools
