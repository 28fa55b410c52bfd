// `haystack monitor`: a live terminal view of the LCM traffic (docs/lcm.md): every channel's
// rate, message size and last time, the needle's depth, status and distance to the target, the
// planner's progress; stalled publishers and undecodable messages are flagged.

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "plugins/lcm/channel_monitor.h"
#include "plugins/lcm/lcm_connection.h"
#include "tools/haystack/commands.h"

namespace haystack::tools {

namespace {

volatile std::sig_atomic_t g_interrupted = 0;
void onInterrupt(int) { g_interrupted = 1; }

using Clock = std::chrono::steady_clock;

struct MonitorCommand : Command {
  std::string url;
  std::string prefix = "HAYSTACK_";
  double duration = 0;
  double refresh = 4;
  bool plain = false;
  int width = 110;

  lcmio::ChannelMonitor* monitor = nullptr;
  Clock::time_point start;

  void handle(const lcm::ReceiveBuffer* buffer, const std::string& channel) {
    const double now = std::chrono::duration<double>(Clock::now() - start).count();
    monitor->receive(channel, buffer->data, buffer->data_size, now);
  }

  int run() override {
    std::shared_ptr<lcm::LCM> lcm;
    try {
      lcm = lcmio::openLcm(url);
    } catch (const lcmio::LcmError& e) {
      std::cerr << "haystack monitor: error: --url: " << e.what() << "\n";
      return 1;
    }
    lcmio::ChannelMonitor channels(prefix);
    monitor = &channels;
    start = Clock::now();
    lcm::Subscription* subscription = lcm->subscribe(".*", &MonitorCommand::handle, this);
    // LCM keeps 30 messages per subscription by default: room for a burst of surfaces.
    subscription->setQueueCapacity(1000);
    std::signal(SIGINT, onInterrupt);
    std::signal(SIGTERM, onInterrupt);
    const bool live = !plain && isatty(STDOUT_FILENO);
    const std::string shown_url = url.empty() ? lcmio::defaultLcmUrl() : url;
    if (!live)
      std::printf("haystack monitor: listening on %s%s\n", shown_url.c_str(),
                  duration > 0 ? (" for " + std::to_string(duration) + " s").c_str() : "");
    std::fflush(stdout);
    auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
    double next_draw = 0;
    while (!g_interrupted && (duration <= 0 || elapsed() < duration)) {
      if (lcm->handleTimeout(50) < 0) {
        std::cerr << "haystack monitor: error: LCM stopped receiving on " << shown_url << "\n";
        break;
      }
      const double now = elapsed();
      if (live && now >= next_draw) {
        next_draw = now + 1.0 / refresh;
        // Home, clear, draw: one write, so the screen does not flicker.
        std::string screen = "\x1b[H\x1b[2J";
        char head[256];
        std::snprintf(head, sizeof(head),
                      "haystack monitor  %s  %.0f s  %ld messages  (Ctrl-C to stop)\n\n",
                      shown_url.c_str(), now, channels.messages());
        screen += head + channels.view(now, width);
        std::fwrite(screen.data(), 1, screen.size(), stdout);
        std::fflush(stdout);
      }
    }
    const double now = elapsed();
    // The last view, as a report (also what a script reads when stdout is not a terminal).
    std::printf("%shaystack monitor: %ld messages on %zu channels in %.1f s, %ld undecodable\n\n",
                live ? "\n" : "", channels.messages(), channels.channels().size(), now,
                channels.undecodable());
    std::fputs(channels.view(now, width).c_str(), stdout);
    std::fflush(stdout);
    lcm->unsubscribe(subscription);
    return 0;
  }
};

}  // namespace

std::unique_ptr<Command> addMonitorCommand(CLI::App& app) {
  auto command = std::make_unique<MonitorCommand>();
  auto* sub = app.add_subcommand(
      "monitor",
      "Watch the LCM traffic live: every channel's rate, size and last time, the needle, the "
      "planner's progress; flags stalled publishers and messages it cannot decode");
  command->app = sub;
  sub->add_option("--url", command->url,
                  "LCM URL (default: $LCM_DEFAULT_URL, else udpm://239.255.76.67:7667?ttl=0)");
  sub->add_option("--prefix", command->prefix,
                  "our channels' prefix: messages on it that are not ours count as undecodable")
      ->capture_default_str();
  sub->add_option("--duration", command->duration,
                  "stop after this many seconds and print the report (0: at Ctrl-C)")
      ->capture_default_str()
      ->check(kNonNegativeNumber);
  sub->add_option("--refresh", command->refresh, "redraws a second")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 60.0));
  sub->add_option("--width", command->width, "columns of the view")
      ->capture_default_str()
      ->check(CLI::Range(60, 400));
  sub->add_flag("--plain", command->plain,
                "no live screen even on a terminal: only the report at the end");
  return command;
}

}  // namespace haystack::tools
