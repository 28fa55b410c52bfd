// LCM across processes, as a user watches a run (README): `haystack run --lcm` publishes the
// insertion scene over UDP multicast with ttl=0 (the traffic never leaves this host), a separate
// `haystack monitor` and Debian's `lcm-logger` receive it, `haystack replay` exports the log as
// many needle frames as it holds; garbage on our channels is counted, not fatal; the planner's
// progress and result reach the monitor too.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <thread>

#include <lcm/lcm-cpp.hpp>

#include "haystack_msgs/needle_state_t.hpp"
#include "tests/test_support.h"

namespace haystack {
namespace {

using testing::runCommand;

/// Makes loopback multicast work where there is no route for it (a host without a default
/// route): `ip route add 224.0.0.0/4 dev lo`, as root. Where a route exists, ttl=0 keeps the
/// traffic on the host. Returns what is wrong when it cannot.
std::string ensureMulticastRoute() {
  if (runCommand("ip route get 239.255.76.67").exit_code == 0) return "";
  if (geteuid() != 0) return "no multicast route, and adding one needs root";
  const auto added = runCommand("ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo");
  if (added.exit_code != 0) return "cannot add the loopback multicast route: " + added.output;
  return "";
}

/// LCM's recommended receive buffers (its documentation: 2 MB), so that a burst of surfaces
/// (a 180 kB init arrives as three 64 kB datagrams at once) is not dropped by a receiver not yet
/// scheduled; only raised, as root. Returns what is wrong when it cannot.
std::string ensureReceiveBuffers() {
  const auto current = runCommand("sysctl -n net.core.rmem_max net.core.rmem_default");
  if (current.exit_code != 0) return "cannot read the receive buffer sizes: " + current.output;
  std::istringstream in(current.output);
  long max = 0, initial = 0;
  in >> max >> initial;
  constexpr long kWanted = 2097152;
  if (max >= kWanted && initial >= kWanted) return "";
  if (geteuid() != 0) return "receive buffers under 2 MB, and raising them needs root";
  const auto raised =
      runCommand("sysctl -q -w net.core.rmem_max=" + std::to_string(std::max(max, kWanted)) +
                 " net.core.rmem_default=" + std::to_string(std::max(initial, kWanted)));
  if (raised.exit_code != 0) return "cannot raise the receive buffers: " + raised.output;
  return "";
}

/// A URL of our own (a port from the process id), so that nothing else on the host mixes in.
std::string privateUrl() {
  return "udpm://239.255.76.67:" + std::to_string(17000 + getpid() % 20000) + "?ttl=0";
}

/// The count of a channel in a monitor's or replay's table.
long messagesOn(const std::string& report, const std::string& channel) {
  std::smatch m;
  const std::regex row(channel + R"(\s+\S+\s+(?:[0-9.]+\s+[0-9.]+ [kM]?B\s+)?([0-9]+))");
  if (!std::regex_search(report, m, row)) return -1;
  return std::stol(m[1]);
}

TEST(LcmCrossProcessTest, RunIsSeenLiveByMonitorAndLoggerAndReplayExportsItsFrames) {
  ASSERT_EQ(ensureMulticastRoute(), "");
  ASSERT_EQ(ensureReceiveBuffers(), "");
  const std::string dir = testing::scratchDir("lcm_cross_process");
  const std::string url = privateUrl();
  const std::string log = dir + "/run.lcm", monitor_out = dir + "/monitor.txt";
  const std::string haystack = testing::haystackBinary();
  const std::string scene = std::string(HAYSTACK_SCENES_DIR) + "/insertion/needle_wall_liver.scn";
  constexpr int kSteps = 30;

  // Receivers first, in the background; stopped with SIGINT once the run is over.
  const auto started = runCommand("(lcm-logger --lcm-url='" + url + "' -f " + log + " > " + dir +
                                  "/logger.txt 2>&1 & echo $! > " + dir + "/logger.pid); (" +
                                  haystack + " monitor --url '" + url + "' --plain > " +
                                  monitor_out + " 2>&1 & echo $! > " + dir + "/monitor.pid)");
  ASSERT_EQ(started.exit_code, 0) << started.output;
  std::this_thread::sleep_for(std::chrono::seconds(2));

  // The run, one thread for its steps so the receivers keep a core.
  const auto run = runCommand(haystack + " run " + scene + " --steps " + std::to_string(kSteps) +
                              " --threads 1 --lcm '" + url + "' --lcm-rate 0");
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find(" 0 dropped, 0 failed"), std::string::npos) << run.output;

  // Garbage on our channels, from this process: a cut needle state, random bytes behind its
  // fingerprint, a length of 2^31 - 1, and bytes of no type.
  {
    lcm::LCM sender(url);
    ASSERT_TRUE(sender.good());
    haystack_msgs::needle_state_t m{};
    m.num_frames = 2;
    m.position = {{0, 0, 0}, {1, 1, 1}};
    m.orientation = {{1, 0, 0, 0}, {1, 0, 0, 0}};
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(m.getEncodedSize()));
    m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
    sender.publish("HAYSTACK_NEEDLE", bytes.data(), static_cast<unsigned>(bytes.size() / 2));
    std::mt19937 random(7);
    auto scrambled = bytes;
    for (std::size_t i = 8; i < scrambled.size(); ++i)
      scrambled[i] = static_cast<std::uint8_t>(random());
    sender.publish("HAYSTACK_NEEDLE", scrambled.data(), static_cast<unsigned>(scrambled.size()));
    auto huge = bytes;
    // num_frames: after fingerprint 8, utime 8, step 8, time 8, scene (4 + 1).
    huge[37] = 0x7F, huge[38] = huge[39] = huge[40] = 0xFF;
    sender.publish("HAYSTACK_NEEDLE", huge.data(), static_cast<unsigned>(huge.size()));
    const std::uint8_t noise[3] = {1, 2, 3};
    sender.publish("HAYSTACK_SURFACE_UPDATE", noise, sizeof(noise));
  }
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const auto stopped = runCommand("kill -INT $(cat " + dir + "/logger.pid) $(cat " + dir +
                                  "/monitor.pid); sleep 2; cat " + monitor_out);
  const std::string report = stopped.output;

  // The monitor saw every step and the garbage, and said what it was.
  EXPECT_EQ(messagesOn(report, "HAYSTACK_NEEDLE"), kSteps + 3) << report;
  EXPECT_NE(report.find("4 undecodable"), std::string::npos) << report;
  EXPECT_NE(report.find("needle  t 0.300 s, step 30"), std::string::npos) << report;
  EXPECT_NE(report.find("/AbdominalWall/dofs"), std::string::npos) << report;
  EXPECT_GT(messagesOn(report, "HAYSTACK_SURFACE_INIT"), 0) << report;

  // The logger's file, replayed: as many needle frames as steps, the garbage counted.
  const auto replay = runCommand(haystack + " replay " + log + " --vtk " + dir + "/vtk");
  ASSERT_EQ(replay.exit_code, 0) << replay.output;
  EXPECT_EQ(messagesOn(replay.output, "HAYSTACK_NEEDLE"), kSteps + 3) << replay.output;
  EXPECT_NE(replay.output.find("4 undecodable"), std::string::npos) << replay.output;
  std::smatch frames;
  ASSERT_TRUE(std::regex_search(replay.output, frames, std::regex(R"(needle\s+([0-9]+) frames)")))
      << replay.output;
  EXPECT_EQ(std::stoi(frames[1]), kSteps);
  int needle_files = 0;
  for (const auto& f : std::filesystem::directory_iterator(dir + "/vtk"))
    if (f.path().filename().string().rfind("needle_", 0) == 0) ++needle_files;
  EXPECT_EQ(needle_files, kSteps);
  EXPECT_TRUE(std::filesystem::exists(dir + "/vtk/needle.pvd"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/vtk/AbdominalWall_dofs.pvd"));

  // A log cut in the middle of an event: replay says so and exports what is whole.
  std::filesystem::copy_file(log, dir + "/cut.lcm");
  std::filesystem::resize_file(dir + "/cut.lcm", std::filesystem::file_size(log) - 100);
  const auto cut = runCommand(haystack + " replay " + dir + "/cut.lcm");
  EXPECT_EQ(cut.exit_code, 0) << cut.output;
  EXPECT_NE(cut.output.find("that are not a whole event"), std::string::npos) << cut.output;
}

TEST(LcmCrossProcessTest, PlannerProgressAndResultReachTheMonitor) {
  ASSERT_EQ(ensureMulticastRoute(), "");
  const std::string dir = testing::scratchDir("lcm_plan");
  const std::string url = privateUrl();
  const std::string haystack = testing::haystackBinary();
  const auto started = runCommand("(" + haystack + " monitor --url '" + url + "' --plain > " + dir +
                                  "/monitor.txt 2>&1 & echo $! > " + dir + "/monitor.pid)");
  ASSERT_EQ(started.exit_code, 0) << started.output;
  std::this_thread::sleep_for(std::chrono::seconds(2));
  const auto plan = runCommand(haystack + " plan " + HAYSTACK_SCENES_DIR +
                               "/datasets/DS1/DS1.scn --method static -q --lcm '" + url + "'");
  EXPECT_EQ(plan.exit_code, 0) << plan.output;
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const auto report =
      runCommand("kill -INT $(cat " + dir + "/monitor.pid); sleep 2; cat " + dir + "/monitor.txt");
  EXPECT_GT(messagesOn(report.output, "HAYSTACK_PLAN_PROGRESS"), 0) << report.output;
  EXPECT_EQ(messagesOn(report.output, "HAYSTACK_PLAN_RESULT"), 1) << report.output;
  EXPECT_NE(report.output.find("plan done (static)"), std::string::npos) << report.output;
  EXPECT_NE(report.output.find("plan    DS1 static"), std::string::npos) << report.output;
  EXPECT_NE(report.output.find(" 0 undecodable"), std::string::npos) << report.output;
}

TEST(LcmCrossProcessTest, MalformedUrlsAreRefusedWithTheReason) {
  const std::string haystack = testing::haystackBinary();
  const auto run =
      runCommand(haystack + " run " + HAYSTACK_SCENES_DIR +
                 "/insertion/needle_wall_liver.scn --steps 1 --lcm udpm://1.2.3.4:7667");
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.output.find("--lcm: url \"udpm://1.2.3.4:7667\": malformed LCM URL: \"1.2.3.4\" is "
                            "not a multicast group"),
            std::string::npos)
      << run.output;
  const auto monitor =
      runCommand(haystack + " monitor --url 'udpm://239.1.1.1:7667?ttl=zero' --duration 1");
  EXPECT_EQ(monitor.exit_code, 1);
  EXPECT_NE(monitor.output.find("ttl \"zero\" is not in 0..255"), std::string::npos)
      << monitor.output;
  const auto replay =
      runCommand(haystack + " replay " + HAYSTACK_SCENES_DIR + "/insertion/README.md");
  EXPECT_EQ(replay.exit_code, 1);
  EXPECT_NE(replay.output.find("as an LCM log"), std::string::npos) << replay.output;
}

}  // namespace
}  // namespace haystack
