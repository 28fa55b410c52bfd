// The message types of haystack_msgs: every one round-trips through LCM (memq://) with its
// fields intact; the layout check agrees with lcm-gen's encoder on every type; truncated,
// oversized and garbage messages are refused without crashing the decoders.

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <thread>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "haystack_msgs/needle_state_t.hpp"
#include "haystack_msgs/plan_progress_t.hpp"
#include "haystack_msgs/plan_result_t.hpp"
#include "haystack_msgs/surface_init_t.hpp"
#include "haystack_msgs/surface_update_t.hpp"
#include "plugins/lcm/channel_monitor.h"
#include "plugins/lcm/lcm_broadcaster.h"
#include "plugins/lcm/lcm_connection.h"
#include "plugins/lcm/message_check.h"

namespace haystack::lcmio {
namespace {

using namespace haystack_msgs;

// Messages with every field set to a value of its own, `n` elements in every array.
plan_candidate_t candidate(int n, double base) {
  plan_candidate_t m;
  m.index = 7;
  m.phase = "tracking";
  m.iteration = 3;
  for (int i = 0; i < 3; ++i) {
    m.entry[i] = base + 0.1 * i;
    m.direction[i] = base - 0.2 * i;
    m.tip[i] = base * 2 + i;
    m.target_centre_after[i] = -base + i;
  }
  m.depth = 0.066;
  m.azimuth = -1.57;
  m.tilt = 0.12;
  m.f = 0.314;
  m.f_vessels = 0.1;
  m.f_bones = 0.2;
  m.f_ablation = 0.3;
  m.f_depth = 0.4;
  m.outcome = "reached target";
  m.reason = "";
  m.distance_to_centre = 0.0021;
  m.steps = 124;
  m.simulation_seconds = 3.8;
  m.num_needle_points = n;
  for (int i = 0; i < n; ++i) m.needle.push_back({base + i, base - i, 0.5 * i});
  return m;
}

needle_state_t needleState(int n) {
  needle_state_t m;
  m.utime = 1'700'000'000'000'000;
  m.step = 42;
  m.time = 0.42;
  m.scene = "scenes/datasets/DS1/DS1.scn";
  m.num_frames = n;
  for (int i = 0; i < n; ++i) {
    m.position.push_back({0.01 * i, -0.02 * i, 0.003 * i});
    m.orientation.push_back({1.0, 0.001 * i, 0.0, -0.002 * i});
  }
  for (int i = 0; i < 3; ++i) {
    m.tip[i] = 0.1 + i;
    m.tip_direction[i] = i == 2 ? 1.0 : 0.0;
    m.target_centre[i] = -0.05 * i;
  }
  m.depth = 0.05;
  m.max_depth = 0.066;
  m.status = needle_state_t::STATUS_LEFT_TARGET;
  m.status_name = "left target";
  m.entered_target = true;
  m.has_target = true;
  m.tip_to_target = 0.004;
  m.num_tissues = n > 0 ? 2 : 0;
  for (int k = 0; k < m.num_tissues; ++k) {
    needle_tissue_t t;
    t.name = k == 0 ? "/wallInsertion" : "/liverInsertion";
    t.tissue = k == 0 ? "/AbdominalWall/dofs" : "/Liver/dofs";
    t.punctured = true;
    t.tip_outside = k == 0;
    t.in_contact = false;
    t.shaft_points = 5 + k;
    t.contact_force = 0.0;
    t.cutting_force = 0.3 + k;
    t.axial_force = 0.7 + k;
    t.needle_force[0] = 0.1;
    t.needle_force[1] = -0.2;
    t.needle_force[2] = -0.7 - k;
    m.tissues.push_back(t);
  }
  m.solver_iterations = 37;
  m.solver_error = 3e-9;
  m.solver_converged = true;
  return m;
}

surface_init_t surfaceInit(int n) {
  surface_init_t m;
  m.utime = 5;
  m.name = "/Liver/dofs";
  m.kind = surface_init_t::KIND_TISSUE;
  m.num_vertices = n;
  for (int i = 0; i < n; ++i) m.position.push_back({0.1 * i, 0.2 * i, -0.3 * i});
  m.num_triangles = n > 2 ? n - 2 : 0;
  for (int i = 0; i < m.num_triangles; ++i) m.triangles.push_back({i, i + 1, i + 2});
  return m;
}

surface_update_t surfaceUpdate(int n) {
  surface_update_t m;
  m.utime = 6;
  m.step = 9;
  m.time = 0.09;
  m.name = "/Liver/Tumour/surface";
  m.num_vertices = n;
  m.num_values = 3 * n;
  for (int i = 0; i < 3 * n; ++i) m.position.push_back(0.001f * static_cast<float>(i));
  return m;
}

plan_progress_t planProgress(int n) {
  plan_progress_t m;
  m.utime = 8;
  m.scene = "DS1.scn";
  m.dataset = "DS1";
  m.method = "hst";
  m.phase = "refinement";
  m.iteration = 4;
  m.simulations = 9;
  m.budget = 100;
  m.elapsed = 31.5;
  m.best_f = 0.314;
  m.has_candidate = true;
  m.candidate = candidate(n, 0.25);
  return m;
}

plan_result_t planResult(int n) {
  plan_result_t m;
  m.utime = 10;
  m.scene = "DS1.scn";
  m.dataset = "DS1";
  m.method = "hst";
  m.static_plan = candidate(n, -0.5);
  m.best = candidate(n + 1, 0.75);
  m.simulations = 9;
  m.seconds = 32.3;
  m.stop_reason = "target reached and f improved by < 1e-3";
  return m;
}

template <class Message>
std::vector<std::uint8_t> encode(const Message& m) {
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(m.getEncodedSize()));
  EXPECT_EQ(m.encode(bytes.data(), 0, static_cast<int>(bytes.size())),
            static_cast<int>(bytes.size()));
  return bytes;
}

/// Receives whole messages on memq:// as bytes.
struct Inbox {
  void handle(const lcm::ReceiveBuffer* buffer, const std::string& channel) {
    const auto* b = static_cast<const std::uint8_t*>(buffer->data);
    received.emplace_back(channel, std::vector<std::uint8_t>(b, b + buffer->data_size));
  }
  std::vector<std::pair<std::string, std::vector<std::uint8_t>>> received;
};

/// Sends `message` through an LcmBroadcaster on memq:// and returns it as received and decoded.
template <class Message>
Message roundTrip(const Message& message, MessageType type) {
  auto lcm = openLcm("memq://");
  Inbox inbox;
  auto* subscription = lcm->subscribe("TEST_.*", &Inbox::handle, &inbox);
  {
    LcmBroadcaster broadcaster("memq://");
    broadcaster.send("TEST_CHANNEL", message, LcmBroadcaster::Delivery::kEvery);
    EXPECT_TRUE(broadcaster.flush(5.0));
  }
  while (inbox.received.empty() && lcm->handleTimeout(1000) > 0) {
  }
  lcm->unsubscribe(subscription);
  EXPECT_EQ(inbox.received.size(), 1u);
  if (inbox.received.empty()) return Message{};
  const auto& bytes = inbox.received.front().second;
  EXPECT_EQ(inbox.received.front().first, "TEST_CHANNEL");
  EXPECT_EQ(messageType(bytes.data(), bytes.size()), type);
  std::string problem;
  auto decoded = decodeMessage<Message>(type, bytes.data(), bytes.size(), problem);
  EXPECT_TRUE(decoded) << problem;
  // Re-encoding what was decoded gives the bytes sent: every field came through.
  EXPECT_EQ(encode(*decoded), encode(message));
  return decoded ? *decoded : Message{};
}

void expectSame(const plan_candidate_t& a, const plan_candidate_t& b) {
  EXPECT_EQ(a.index, b.index);
  EXPECT_EQ(a.phase, b.phase);
  EXPECT_EQ(a.outcome, b.outcome);
  EXPECT_EQ(a.f, b.f);
  EXPECT_EQ(a.f_depth, b.f_depth);
  EXPECT_EQ(a.entry[2], b.entry[2]);
  EXPECT_EQ(a.needle, b.needle);
}

TEST(LcmMessagesTest, NeedleStateRoundTripsThroughMemq) {
  const needle_state_t sent = needleState(5);
  const needle_state_t got = roundTrip(sent, MessageType::kNeedleState);
  EXPECT_EQ(got.step, 42);
  EXPECT_EQ(got.time, 0.42);
  EXPECT_EQ(got.scene, sent.scene);
  EXPECT_EQ(got.position, sent.position);
  EXPECT_EQ(got.orientation, sent.orientation);
  EXPECT_EQ(got.tip[1], sent.tip[1]);
  EXPECT_EQ(got.status, needle_state_t::STATUS_LEFT_TARGET);
  EXPECT_EQ(got.status_name, "left target");
  ASSERT_EQ(got.tissues.size(), 2u);
  EXPECT_EQ(got.tissues[1].tissue, "/Liver/dofs");
  EXPECT_EQ(got.tissues[1].needle_force[2], -1.7);
  EXPECT_TRUE(got.tissues[0].tip_outside);
  EXPECT_EQ(got.solver_iterations, 37);
}

TEST(LcmMessagesTest, SurfacesRoundTripThroughMemq) {
  const surface_init_t init = roundTrip(surfaceInit(6), MessageType::kSurfaceInit);
  EXPECT_EQ(init.name, "/Liver/dofs");
  EXPECT_EQ(init.kind, surface_init_t::KIND_TISSUE);
  EXPECT_EQ(init.position, surfaceInit(6).position);
  EXPECT_EQ(init.triangles, surfaceInit(6).triangles);
  const surface_update_t update = roundTrip(surfaceUpdate(4), MessageType::kSurfaceUpdate);
  EXPECT_EQ(update.position, surfaceUpdate(4).position);
  EXPECT_EQ(update.num_values, 12);
}

TEST(LcmMessagesTest, PlanMessagesRoundTripThroughMemq) {
  const plan_progress_t progress = roundTrip(planProgress(3), MessageType::kPlanProgress);
  EXPECT_EQ(progress.method, "hst");
  EXPECT_EQ(progress.dataset, "DS1");
  EXPECT_EQ(progress.budget, 100);
  EXPECT_TRUE(progress.has_candidate);
  expectSame(progress.candidate, planProgress(3).candidate);
  const plan_result_t result = roundTrip(planResult(2), MessageType::kPlanResult);
  expectSame(result.static_plan, planResult(2).static_plan);
  expectSame(result.best, planResult(2).best);
  EXPECT_EQ(result.stop_reason, planResult(2).stop_reason);
}

/// Every type, with empty and filled arrays: the layout check accepts lcm-gen's bytes, and
/// refuses every shorter prefix and one byte more.
template <class Message>
void expectLayoutAgrees(const Message& m, MessageType type) {
  const auto bytes = encode(m);
  EXPECT_EQ(checkMessage(type, bytes.data(), bytes.size()), "") << messageTypeName(type);
  for (std::size_t cut = 0; cut < bytes.size(); ++cut)
    EXPECT_NE(checkMessage(type, bytes.data(), cut), "")
        << messageTypeName(type) << " cut at " << cut;
  auto longer = bytes;
  longer.push_back(0);
  EXPECT_EQ(checkMessage(type, longer.data(), longer.size()),
            "1 bytes after the end of the message");
}

TEST(LcmMessagesTest, LayoutCheckAgreesWithTheEncoderOnEveryType) {
  for (int n : {0, 1, 4}) {
    expectLayoutAgrees(needleState(n), MessageType::kNeedleState);
    expectLayoutAgrees(surfaceInit(n), MessageType::kSurfaceInit);
    expectLayoutAgrees(surfaceUpdate(n), MessageType::kSurfaceUpdate);
    expectLayoutAgrees(planProgress(n), MessageType::kPlanProgress);
    expectLayoutAgrees(planResult(n), MessageType::kPlanResult);
  }
  const auto bytes = encode(needleState(2));
  EXPECT_EQ(checkMessage(MessageType::kSurfaceInit, bytes.data(), bytes.size()),
            "fingerprint is not surface_init_t's");
}

/// Writes a big-endian int32 at `offset`.
void putInt32(std::vector<std::uint8_t>& bytes, std::size_t offset, std::int32_t value) {
  const auto v = static_cast<std::uint32_t>(value);
  for (int i = 0; i < 4; ++i) bytes[offset + i] = static_cast<std::uint8_t>(v >> (24 - 8 * i));
}

TEST(LcmMessagesTest, OversizedAndNegativeLengthsAreRefusedBeforeDecoding) {
  // surface_update_t: fingerprint 8, utime 8, step 8, time 8, name (4 + len), num_vertices 4,
  // num_values 4, then the floats.
  const surface_update_t m = surfaceUpdate(2);
  auto bytes = encode(m);
  const std::size_t num_values_at = 8 + 8 + 8 + 8 + 4 + (m.name.size() + 1) + 4;
  putInt32(bytes, num_values_at, 2'000'000'000);  // 8 GB of floats if decoded blindly
  std::string problem;
  EXPECT_FALSE(decodeMessage<surface_update_t>(MessageType::kSurfaceUpdate, bytes.data(),
                                               bytes.size(), problem));
  EXPECT_NE(problem.find("truncated: position needs 8000000000 bytes"), std::string::npos)
      << problem;
  putInt32(bytes, num_values_at, -3);
  EXPECT_FALSE(decodeMessage<surface_update_t>(MessageType::kSurfaceUpdate, bytes.data(),
                                               bytes.size(), problem));
  EXPECT_EQ(problem, "negative length -3 in num_values");
  // A string length of zero (lcm-gen would read -1 characters).
  auto named = encode(m);
  putInt32(named, 32, 0);
  EXPECT_FALSE(decodeMessage<surface_update_t>(MessageType::kSurfaceUpdate, named.data(),
                                               named.size(), problem));
  EXPECT_EQ(problem, "string length 0 in name");
}

TEST(LcmMessagesTest, GarbageAfterAValidFingerprintNeverCrashesTheMonitor) {
  // Random bytes behind each type's fingerprint (fixed seed): each is refused or decodes into a
  // message whose arrays fit in its bytes; the monitor counts those refused.
  std::mt19937 random(20261220);
  ChannelMonitor monitor;
  const std::vector<std::vector<std::uint8_t>> valid = {
      encode(needleState(3)), encode(surfaceInit(5)), encode(surfaceUpdate(5)),
      encode(planProgress(2)), encode(planResult(2))};
  long refused = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    auto bytes = valid[static_cast<std::size_t>(trial) % valid.size()];
    const MessageType type = messageType(bytes.data(), bytes.size());
    // Keep the fingerprint; scramble a few bytes or all of them; sometimes cut or extend.
    if (trial % 3 == 0) {
      for (std::size_t i = 8; i < bytes.size(); ++i) bytes[i] = static_cast<std::uint8_t>(random());
    } else {
      for (int k = 0; k < 4; ++k)
        bytes[8 + random() % (bytes.size() - 8)] = static_cast<std::uint8_t>(random());
    }
    if (trial % 5 == 1) bytes.resize(8 + random() % (bytes.size() - 8));
    if (trial % 7 == 2) bytes.resize(bytes.size() + random() % 64, 0xFF);
    const bool ok = checkMessage(type, bytes.data(), bytes.size()).empty();
    refused += ok ? 0 : 1;
    monitor.receive("HAYSTACK_GARBAGE", bytes.data(), bytes.size(), 0.001 * trial);
  }
  EXPECT_GT(refused, 1000) << "most scrambled messages are not whole messages";
  EXPECT_EQ(monitor.undecodable(), refused);
  EXPECT_EQ(monitor.channels().at("HAYSTACK_GARBAGE").undecodable, refused);
  // Bytes of no type of ours on our prefix are undecodable too; elsewhere they are someone else's.
  const std::uint8_t noise[5] = {1, 2, 3, 4, 5};
  monitor.receive("HAYSTACK_NOISE", noise, sizeof(noise), 3.0);
  monitor.receive("OTHER_CHANNEL", noise, sizeof(noise), 3.0);
  EXPECT_EQ(monitor.undecodable(), refused + 1);
  EXPECT_FALSE(monitor.channels().at("OTHER_CHANNEL").ours);
  EXPECT_NE(monitor.view(3.0).find("could not be decoded"), std::string::npos);
}

TEST(LcmMessagesTest, MonitorRatesAndStalls) {
  ChannelMonitor monitor;
  const auto bytes = encode(needleState(2));
  for (int i = 0; i <= 40; ++i)
    monitor.receive("HAYSTACK_NEEDLE", bytes.data(), bytes.size(), 0.05 * i);  // 20 Hz for 2 s
  const auto& c = monitor.channels().at("HAYSTACK_NEEDLE");
  EXPECT_NEAR(monitor.rate(c, 2.0), 20.0, 0.6);
  EXPECT_FALSE(monitor.stalled(c, 2.1));
  EXPECT_TRUE(monitor.stalled(c, 3.5)) << "silent 1.5 s after 20 Hz";
  ASSERT_TRUE(monitor.needle());
  EXPECT_EQ(monitor.needle()->status_name, "left target");
  const std::string view = monitor.view(3.5);
  EXPECT_NE(view.find("STALLED"), std::string::npos) << view;
  EXPECT_NE(view.find("tip to target centre 4.0 mm"), std::string::npos) << view;
}

TEST(LcmMessagesTest, BroadcasterKeepsTheLatestStateAndCountsWhatItReplaced) {
  auto lcm = openLcm("memq://");
  Inbox inbox;
  auto* subscription = lcm->subscribe("STATE|EVENT", &Inbox::handle, &inbox);
  LcmBroadcaster::Stats stats;
  {
    LcmBroadcaster broadcaster("memq://");
    for (int i = 0; i < 200; ++i) {
      needle_state_t m = needleState(1);
      m.step = i;
      broadcaster.send("STATE", m, LcmBroadcaster::Delivery::kLatest);
      broadcaster.send("EVENT", m, LcmBroadcaster::Delivery::kEvery);
    }
    EXPECT_TRUE(broadcaster.flush(5.0));
    stats = broadcaster.stats();
  }
  while (lcm->handleTimeout(100) > 0) {
  }
  lcm->unsubscribe(subscription);
  std::vector<std::int64_t> states, events;
  for (const auto& [channel, bytes] : inbox.received) {
    needle_state_t m;
    ASSERT_EQ(m.decode(bytes.data(), 0, static_cast<int>(bytes.size())),
              static_cast<int>(bytes.size()));
    (channel == "STATE" ? states : events).push_back(m.step);
  }
  ASSERT_EQ(events.size(), 200u) << "every event is sent";
  for (int i = 0; i < 200; ++i) EXPECT_EQ(events[static_cast<std::size_t>(i)], i);
  ASSERT_FALSE(states.empty());
  EXPECT_EQ(states.back(), 199) << "the newest state is never lost";
  EXPECT_TRUE(std::is_sorted(states.begin(), states.end()));
  EXPECT_EQ(stats.offered, 400);
  EXPECT_EQ(stats.sent + stats.replaced, 400);
  EXPECT_EQ(static_cast<long>(states.size()), 200 - stats.replaced);
  EXPECT_EQ(stats.dropped, 0);
}

TEST(LcmMessagesTest, ANewerStateQueuesBehindEventsSentAfterTheOlderOne) {
  // Paced at 0.2 MB/s, a 100 kB message holds the sending thread 0.5 s: meanwhile a state, an
  // event (a surface's init) and a newer state are queued. The newer state replaces the older
  // one and goes after the event: a receiver never ends on the event's older positions.
  auto lcm = openLcm("memq://");
  Inbox inbox;
  auto* subscription = lcm->subscribe("ORDER_.*", &Inbox::handle, &inbox);
  {
    LcmBroadcaster broadcaster("memq://", 0.2e6);
    const surface_update_t big = surfaceUpdate(8000);  // 96 kB
    broadcaster.send("ORDER_BIG", big, LcmBroadcaster::Delivery::kEvery);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    broadcaster.send("ORDER_BIG", big, LcmBroadcaster::Delivery::kEvery);  // waits its turn
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    needle_state_t older = needleState(1), newer = needleState(1);
    older.step = 1;
    newer.step = 2;
    broadcaster.send("ORDER_STATE", older, LcmBroadcaster::Delivery::kLatest);
    broadcaster.send("ORDER_EVENT", surfaceInit(3), LcmBroadcaster::Delivery::kEvery);
    broadcaster.send("ORDER_STATE", newer, LcmBroadcaster::Delivery::kLatest);
    EXPECT_TRUE(broadcaster.flush(10.0));
    EXPECT_EQ(broadcaster.stats().replaced, 1);
  }
  while (lcm->handleTimeout(100) > 0) {
  }
  lcm->unsubscribe(subscription);
  std::vector<std::string> order;
  for (const auto& [channel, bytes] : inbox.received) order.push_back(channel);
  EXPECT_EQ(order,
            (std::vector<std::string>{"ORDER_BIG", "ORDER_BIG", "ORDER_EVENT", "ORDER_STATE"}));
  const auto& last = inbox.received.back().second;
  needle_state_t m;
  ASSERT_GT(m.decode(last.data(), 0, static_cast<int>(last.size())), 0);
  EXPECT_EQ(m.step, 2);
}

TEST(LcmMessagesTest, OversizedMessagesAreRefusedUnread) {
  std::vector<std::uint8_t> bytes = encode(surfaceUpdate(1));
  bytes.resize(kMaxMessageBytes + 1);
  std::string problem;
  EXPECT_FALSE(decodeMessage<surface_update_t>(MessageType::kSurfaceUpdate, bytes.data(),
                                               bytes.size(), problem));
  EXPECT_EQ(problem, "oversized: 67108865 bytes (decoded up to 64 MB)");
}

TEST(LcmMessagesTest, UrlsAreCheckedWithAReason) {
  EXPECT_EQ(checkLcmUrl("udpm://239.255.76.67:7667?ttl=0"), "");
  EXPECT_EQ(checkLcmUrl("memq://"), "");
  EXPECT_EQ(checkLcmUrl("file:///tmp/x.lcm?mode=w"), "");
  EXPECT_EQ(checkLcmUrl("udpm://10.0.0.1:7667"),
            "\"10.0.0.1\" is not a multicast group (224.0.0.0 to 239.255.255.255)");
  EXPECT_EQ(checkLcmUrl("udpm://239.255.76.67:7667?tll=0"), "unknown option \"tll\" for udpm://");
  EXPECT_EQ(checkLcmUrl("udpm://239.255.76.67:99999"), "port 99999 is not in 1..65535");
  EXPECT_EQ(checkLcmUrl("239.255.76.67:7667"),
            "expected PROVIDER://NETWORK[?OPTIONS], e.g. udpm://239.255.76.67:7667?ttl=0");
  EXPECT_EQ(checkLcmUrl("udp://239.255.76.67:7667"),
            "unknown provider \"udp\" (LCM 1.3.1 has udpm, memq, file, tcpq)");
  EXPECT_THROW(openLcm("udpm://1.2.3.4:1"), LcmError);
}

}  // namespace
}  // namespace haystack::lcmio
