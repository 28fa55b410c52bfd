// LCMPublisher on the insertion scene, received in-process on memq://: a needle state after every
// step (rate 0) matching the scene, the surfaces' triangles once and their moves, nothing for a
// surface that does not move; the rate throttles; a status change and the held-back last step
// are sent.

#include <gtest/gtest.h>

#include <map>

#include <lcm/lcm-cpp.hpp>

#include "components/controller/needle_insertion_controller.h"
#include "components/topology/topology_container.h"
#include "framework/base_mechanical_state.h"
#include "haystack_msgs/needle_state_t.hpp"
#include "haystack_msgs/surface_init_t.hpp"
#include "haystack_msgs/surface_update_t.hpp"
#include "plugins/lcm/lcm_connection.h"
#include "plugins/lcm/lcm_publisher.h"
#include "plugins/lcm/message_check.h"
#include "tests/test_support.h"

namespace haystack::lcmio {
namespace {

using haystack_msgs::needle_state_t;
using haystack_msgs::surface_init_t;
using haystack_msgs::surface_update_t;

struct Received {
  std::vector<needle_state_t> needle;
  std::map<std::string, surface_init_t> inits;
  std::map<std::string, std::vector<surface_update_t>> updates;
  int inits_received = 0;
  void handle(const lcm::ReceiveBuffer* b, const std::string& /*channel*/) {
    const MessageType type = messageType(b->data, b->data_size);
    std::string problem;
    if (type == MessageType::kNeedleState) {
      auto m = decodeMessage<needle_state_t>(type, b->data, b->data_size, problem);
      ASSERT_TRUE(m) << problem;
      needle.push_back(*m);
    } else if (type == MessageType::kSurfaceInit) {
      auto m = decodeMessage<surface_init_t>(type, b->data, b->data_size, problem);
      ASSERT_TRUE(m) << problem;
      inits[m->name] = *m;
      ++inits_received;
    } else if (type == MessageType::kSurfaceUpdate) {
      auto m = decodeMessage<surface_update_t>(type, b->data, b->data_size, problem);
      ASSERT_TRUE(m) << problem;
      updates[m->name].push_back(*m);
    } else {
      ADD_FAILURE() << "a message of no type of ours";
    }
  }
};

class LcmPublisherTest : public testing::DiagnosticsTest {
 protected:
  /// The insertion scene with an LCMPublisher on memq:// (its attributes: `attributes`).
  std::unique_ptr<Scene> scene(const std::string& attributes) {
    SceneOptions options;
    options.init = false;
    auto s = instantiateScene(
        parseSceneFile(std::string(HAYSTACK_SCENES_DIR) + "/insertion/needle_wall_liver.scn"),
        testing::testFactory(), options);
    std::string problem, error;
    auto publisher = testing::testFactory().create("LCMPublisher", "", "", problem);
    publisher->setName("lcm");
    EXPECT_TRUE(publisher->findField("url")->read("memq://", error)) << error;
    std::istringstream in(attributes);
    std::string item;
    while (in >> item) {
      const auto eq = item.find('=');
      EXPECT_TRUE(publisher->findField(item.substr(0, eq))->read(item.substr(eq + 1), error))
          << error;
    }
    s->root().addComponent(std::move(publisher));
    s->init();
    return s;
  }
  /// Everything published so far, once the publisher's thread has sent it.
  void drain(Scene& s, lcm::LCM& lcm) {
    ASSERT_TRUE(s.root().get<LCMPublisher>()->flush(10.0));
    while (lcm.handleTimeout(50) > 0) {
    }
  }
};

TEST_F(LcmPublisherTest, SendsTheNeedleAfterEveryStepAndTheSurfacesAsTheyMove) {
  auto lcm = openLcm("memq://");
  Received got;
  auto* subscription = lcm->subscribe("A_.*", &Received::handle, &got);
  auto s = scene("channelPrefix=A_ rate=0 initPeriod=0");
  constexpr int kSteps = 20;  // the tip, 5 mm before the skin, presses on the wall from step 13
  for (int i = 0; i < kSteps; ++i) s->step();
  drain(*s, *lcm);
  lcm->unsubscribe(subscription);

  ASSERT_EQ(got.needle.size(), static_cast<std::size_t>(kSteps));
  for (int i = 0; i < kSteps; ++i) {
    EXPECT_EQ(got.needle[static_cast<std::size_t>(i)].step, i + 1);
    EXPECT_NEAR(got.needle[static_cast<std::size_t>(i)].time, 0.01 * (i + 1), 1e-12);
  }
  const needle_state_t& last = got.needle.back();
  const auto& controller = *s->root().get<components::NeedleInsertionController>(Search::kDown);
  const auto& frames = controller.needle()->x();
  ASSERT_EQ(last.num_frames, static_cast<int>(frames.size()));
  for (std::size_t f = 0; f < frames.size(); ++f)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(last.position[f][k], frames[f].center[k]);
  EXPECT_EQ(last.tip[0], frames.back().center.x());
  EXPECT_EQ(last.orientation.back()[0], frames.back().orientation.w());
  EXPECT_EQ(last.depth, controller.depth());
  EXPECT_NEAR(last.depth, 0.04 * 0.01 * kSteps, 1e-12) << "4 cm/s";
  EXPECT_EQ(last.status_name, "inserting");
  ASSERT_TRUE(last.has_target);
  Vec3 centre = Vec3::Zero();
  for (const auto& p : controller.target()->x()) centre += p;
  centre /= static_cast<double>(controller.target()->size());
  EXPECT_NEAR(last.tip_to_target, (frames.back().center - centre).norm(), 1e-12);
  ASSERT_EQ(last.num_tissues, 2);
  EXPECT_EQ(last.tissues[0].tissue, "/AbdominalWall/dofs");
  EXPECT_EQ(last.tissues[1].tissue, "/Liver/dofs");

  // The surfaces: the wall's and the liver's boundaries, the tumour, the ribs; triangles once
  // (initPeriod 0), over the points they use.
  ASSERT_EQ(got.inits.size(), 4u);
  EXPECT_EQ(got.inits_received, 4);
  auto* wall =
      dynamic_cast<MechanicalState<Vec3Types>*>(s->root().findComponent("/AbdominalWall/dofs"));
  auto* wall_topology = dynamic_cast<components::TopologyContainer*>(
      s->root().findComponent("/AbdominalWall/topology"));
  ASSERT_TRUE(wall && wall_topology);
  const surface_init_t& wall_init = got.inits.at("/AbdominalWall/dofs");
  EXPECT_EQ(wall_init.kind, surface_init_t::KIND_TISSUE);
  EXPECT_EQ(wall_init.num_triangles, static_cast<int>(wall_topology->boundaryTriangles().size()));
  EXPECT_LT(wall_init.num_vertices, static_cast<int>(wall->size())) << "the boundary's only";
  EXPECT_EQ(got.inits.at("/Liver/Tumour/surface").kind, surface_init_t::KIND_MAPPED);
  EXPECT_EQ(got.inits.at("/Ribs/surface").kind, surface_init_t::KIND_STATIC);
  // Each triangle's first corner is the state's point it names, in the order first used.
  std::map<int, Index> vertex_of;
  for (std::size_t t = 0; t < wall_topology->boundaryTriangles().size(); ++t)
    for (int c = 0; c < 3; ++c)
      vertex_of[wall_init.triangles[t][static_cast<std::size_t>(c)]] =
          wall_topology->boundaryTriangles()[t][static_cast<std::size_t>(c)];
  ASSERT_EQ(vertex_of.size(), static_cast<std::size_t>(wall_init.num_vertices));

  // The wall moves as the needle pushes it: updates carry its points (single precision), from
  // the step the tip touches it; before, it is where the init put it.
  ASSERT_FALSE(got.updates["/AbdominalWall/dofs"].empty());
  EXPECT_GT(got.updates["/AbdominalWall/dofs"].front().step, 12);
  const surface_update_t& moved = got.updates["/AbdominalWall/dofs"].back();
  EXPECT_EQ(moved.step, kSteps);
  for (const auto& [v, point] : vertex_of)
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(moved.position[static_cast<std::size_t>(3 * v + k)],
                static_cast<float>(wall->x()[point][k]));
  EXPECT_TRUE(got.updates["/Ribs/surface"].empty()) << "the ribs do not move";
  EXPECT_EQ(s->root().get<LCMPublisher>()->stats().failed, 0);
}

TEST_F(LcmPublisherTest, RateThrottlesButAStatusChangeAndTheHeldBackLastStepAreSent) {
  auto lcm = openLcm("memq://");
  Received got;
  auto* subscription = lcm->subscribe("B_.*", &Received::handle, &got);
  // One message in 1000 s: only the first step (the status is new) goes out.
  auto s = scene("channelPrefix=B_ rate=0.001 send=needle");
  for (int i = 0; i < 8; ++i) s->step();
  drain(*s, *lcm);
  ASSERT_EQ(got.needle.size(), 1u);
  EXPECT_EQ(got.needle[0].step, 1);
  EXPECT_TRUE(got.inits.empty()) << "send=needle: no surfaces";
  s->root().get<LCMPublisher>()->publishHeldBack();
  drain(*s, *lcm);
  lcm->unsubscribe(subscription);
  ASSERT_EQ(got.needle.size(), 2u);
  EXPECT_EQ(got.needle[1].step, 8);
}

}  // namespace
}  // namespace haystack::lcmio
