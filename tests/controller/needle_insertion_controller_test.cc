// The insertion controller pushes the needle's base at its speed, stops at the maximal depth,
// once the tip has gone through a target surface, or once the shaft meets an obstacle (a rib).

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "components/controller/needle_insertion_controller.h"
#include "framework/base_mechanical_state.h"
#include "framework/scene_graph_builder.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

using components::InsertionStatus;
using components::NeedleInsertionController;

class NeedleInsertionControllerTest : public testing::DiagnosticsTest {
 protected:
  static constexpr double kLength = 0.08;  // m, 4 beams along x

  /// A free needle (no gravity), its base driven by a NeedleInsertionController of
  /// `controller`; `extra` goes into the root node. The needle lies along +x from the origin, or
  /// with `vertical`, along -z with its tip at `tip`.
  std::unique_ptr<Scene> needle(const SceneAttributes& controller,
                                const testing::NodeContent& extra = {},
                                const Vec3* vertical = nullptr) {
    std::vector<double> positions;  // per frame: centre (m), then quaternion (x y z w)
    for (int i = 0; i <= 4; ++i) {
      if (vertical)  // frames turned by 90 degrees about y: their x axis along -z
        positions.insert(positions.end(),
                         {vertical->x(), vertical->y(), vertical->z() + kLength * (4 - i) / 4, 0,
                          0.70710678118654752, 0, 0.70710678118654752});
      else
        positions.insert(positions.end(), {kLength * i / 4, 0, 0, 0, 0, 0, 1});
    }
    SceneGraphBuilder scene;
    scene.root().set("dt", 0.01).set("gravity", Vec3(0, 0, 0));
    SceneNodeBuilder& node = scene.root().child("needle");
    node.add("EulerImplicitSolver").set("rayleighMass", 5);
    node.add("SparseLDLSolver");
    node.add("MechanicalObject", "frames").set("template", "Rigid3d").set("position", positions);
    node.add("MeshTopology").set("lines", std::vector<Index>{0, 1, 1, 2, 2, 3, 3, 4});
    // SOFA's "mass volume I11 ... I33": the inertia per unit mass (m²), row by row.
    node.add("UniformMass")
        .set("totalMass", 0.001)
        .set("vertexMass", std::vector<double>{1, 1, 2e-7, 0, 0, 0, 6e-5, 0, 0, 0, 6e-5});
    node.add("FixedConstraint").set("indices", 0);
    node.add("BeamFEMForceField")
        .set("radius", 0.000635)
        .set("youngModulus", 7.5e10)
        .set("poissonRatio", 0.3);
    node.add("NeedleInsertionController").set(controller);
    if (extra) extra(scene.root());
    return load(scene, "needle.scn");
  }
  /// A node `name` holding the closed surface of the box [lo, hi] (12 triangles, outward).
  static testing::NodeContent box(const std::string& name, const Vec3& lo, const Vec3& hi) {
    return [=](SceneNodeBuilder& root) {
      std::vector<Vec3> corners;
      for (int c = 0; c < 8; ++c)
        corners.emplace_back((c & 4 ? hi : lo).x(), (c & 2 ? hi : lo).y(), (c & 1 ? hi : lo).z());
      SceneNodeBuilder& node = root.child(name);
      node.add("MechanicalObject", "surface").set("position", corners);
      node.add("MeshTopology").set("triangles", std::vector<Index>{0, 1, 3, 0, 3, 2, 4, 6, 7,
                                                                   4, 7, 5, 0, 4, 5, 0, 5, 1,
                                                                   2, 3, 7, 2, 7, 6, 0, 2, 6,
                                                                   0, 6, 4, 1, 5, 7, 1, 7, 3});
    };
  }
  /// Steps until the insertion ends (at most `max_steps`); the tip's position before the last
  /// step goes to `tip_before`.
  static int insert(Scene& s, int max_steps, Vec3* tip_before = nullptr) {
    int steps = 0;
    while (controller(s).status() == InsertionStatus::kInserting && steps < max_steps) {
      if (tip_before) *tip_before = frames(s).back().center;
      s.step();
      ++steps;
    }
    return steps;
  }
  static NeedleInsertionController& controller(Scene& s) {
    return *s.root().get<NeedleInsertionController>(Search::kDown);
  }
  static const std::vector<Rigid3Types::Coord>& frames(Scene& s) {
    return dynamic_cast<Rigid3State*>(s.root().findComponent("/needle/frames"))->x();
  }
};

TEST_F(NeedleInsertionControllerTest, PushesAtItsSpeedAndStopsAtTheMaximalDepth) {
  auto scene = needle({{"speed", 0.04}, {"maxDepth", 0.02}});
  scene->step(10);
  EXPECT_NEAR(frames(*scene)[0].center.x(), 0.004, 1e-12) << "4 cm/s for 0.1 s";
  EXPECT_EQ(controller(*scene).status(), InsertionStatus::kInserting);
  scene->step(60);
  EXPECT_EQ(controller(*scene).status(), InsertionStatus::kMaximalDepth);
  EXPECT_NEAR(frames(*scene)[0].center.x(), 0.02, 1e-12);
  // The needle followed its base, straight.
  EXPECT_NEAR(frames(*scene).back().center.x(), 0.02 + kLength, 1e-5);
  EXPECT_NEAR(frames(*scene).back().center.y(), 0.0, 1e-9);
  // Reset starts the insertion over.
  scene->reset();
  EXPECT_EQ(controller(*scene).status(), InsertionStatus::kInserting);
  EXPECT_EQ(controller(*scene).depth(), 0.0);
  EXPECT_EQ(frames(*scene)[0].center.x(), 0.0);
}

TEST_F(NeedleInsertionControllerTest, StopsWhenTheTipHasGoneThroughTheTarget) {
  // A 1 cm cube ahead of the tip, from 5 mm to 15 mm beyond it.
  const double a = kLength + 0.005, b = kLength + 0.015;
  auto scene = needle({{"speed", 0.04}, {"maxDepth", 0.05}, {"target", "@/tumour/surface"}},
                      box("tumour", Vec3(a, -0.005, -0.005), Vec3(b, 0.005, 0.005)));
  int steps = 0;
  while (controller(*scene).status() == InsertionStatus::kInserting && steps < 200) {
    scene->step();
    ++steps;
    if (steps == 25) {
      EXPECT_TRUE(controller(*scene).enteredTarget()) << "tip 5 mm deep inside";
    }
  }
  EXPECT_EQ(controller(*scene).status(), InsertionStatus::kLeftTarget);
  // The tip lags its base by a little: it leaves after about 15 mm of travel.
  EXPECT_NEAR(controller(*scene).depth(), 0.015, 0.0015);
  EXPECT_GT(frames(*scene).back().center.x(), b);
}

TEST_F(NeedleInsertionControllerTest, RejectsWhatCannotBeDriven) {
  const std::string zero = loadError(
      "<Node name=\"root\"><MechanicalObject template=\"Rigid3d\" position=\"0 0 0 0 0 0 1  "
      "1 0 0 0 0 0 1\"/>\n<NeedleInsertionController direction=\"0 0 0\"/></Node>");
  EXPECT_NE(
      zero.find(
          "bad.scn:2: error: NeedleInsertionController "
          "'needleInsertionController': attribute 'direction': the direction of travel is zero"),
      std::string::npos)
      << zero;
  const std::string index = loadError(
      "<Node name=\"root\"><MechanicalObject template=\"Rigid3d\" position=\"0 0 0 0 0 0 1  "
      "1 0 0 0 0 0 1\"/>\n<NeedleInsertionController index=\"2\"/></Node>");
  EXPECT_NE(index.find("attribute 'index': frame 2 out of range (the needle has 2 frames)"),
            std::string::npos)
      << index;
  const std::string speed = loadError(
      "<Node name=\"root\"><MechanicalObject template=\"Rigid3d\" position=\"0 0 0 0 0 0 1  "
      "1 0 0 0 0 0 1\"/>\n<NeedleInsertionController speed=\"-1\"/></Node>");
  EXPECT_NE(speed.find("speed"), std::string::npos) << speed;
}

// A 1 cm block across the needle's path, from 1 cm beyond the tip: the insertion stops as "hit
// obstacle" at the step during which the tip reaches the block's face, and the base stays put.
TEST_F(NeedleInsertionControllerTest, StopsWhereTheTipReachesAnObstacle) {
  const double face = kLength + 0.01;  // m
  auto scene = needle({{"speed", 0.04}, {"maxDepth", 0.05}, {"obstacles", "@/rib/surface"}},
                      box("rib", Vec3(face, -0.005, -0.005), Vec3(face + 0.01, 0.005, 0.005)));
  Vec3 tip_before;
  insert(*scene, 200, &tip_before);
  const auto& c = controller(*scene);
  ASSERT_EQ(c.status(), InsertionStatus::kHitObstacle);
  const Vec3 tip = frames(*scene).back().center;
  EXPECT_LT(tip_before.x(), face) << "not yet at the step before";
  EXPECT_GE(tip.x(), face);
  EXPECT_LT(tip.x() - tip_before.x(), 0.04 * 0.01 * 1.1) << "within one step's travel (0.4 mm)";
  // The tip lags its base by a little.
  EXPECT_NEAR(c.depth(), 0.01, 0.001);
  ASSERT_TRUE(c.obstacleHit());
  const auto& hit = *c.obstacleHit();
  EXPECT_EQ(hit.path, "/rib/surface");
  EXPECT_EQ(hit.obstacle, 0u);
  EXPECT_EQ(hit.segment, 3u) << "the tip's segment";
  EXPECT_NEAR(hit.point.x(), face, 1e-12) << "on the block's face";
  EXPECT_NEAR(hit.point.y(), 0.0, 1e-6);
  EXPECT_TRUE(hit.shaft_point.isApprox(hit.point));
  EXPECT_NEAR(hit.from_tip, tip.x() - face, 1e-9);
  EXPECT_EQ(hit.depth, c.depth());
  // Reported once, as information.
  int reports = 0;
  for (const auto& d : seen())
    if (d.message.find("hit obstacle /rib/surface (triangle ") != std::string::npos) {
      ++reports;
      EXPECT_EQ(d.severity, Severity::kInfo);
    }
  EXPECT_EQ(reports, 1);
  // The base is no longer pushed.
  const Vec3 base = frames(*scene)[0].center;
  scene->step(10);
  EXPECT_EQ(frames(*scene)[0].center, base);
  EXPECT_EQ(controller(*scene).status(), InsertionStatus::kHitObstacle);
}

TEST_F(NeedleInsertionControllerTest, ResetClearsTheHitAndTheInsertionHitsAgain) {
  auto scene =
      needle({{"speed", 0.04}, {"maxDepth", 0.05}, {"obstacles", "@/rib/surface"}},
             box("rib", Vec3(kLength + 0.01, -0.005, -0.005), Vec3(kLength + 0.02, 0.005, 0.005)));
  const int steps = insert(*scene, 200);
  ASSERT_EQ(controller(*scene).status(), InsertionStatus::kHitObstacle);
  const auto first = *controller(*scene).obstacleHit();
  scene->reset();
  EXPECT_EQ(controller(*scene).status(), InsertionStatus::kInserting);
  EXPECT_FALSE(controller(*scene).obstacleHit());
  EXPECT_EQ(controller(*scene).depth(), 0.0);
  EXPECT_EQ(insert(*scene, 200), steps);
  ASSERT_TRUE(controller(*scene).obstacleHit());
  EXPECT_EQ(controller(*scene).obstacleHit()->point, first.point) << "bit for bit";
  EXPECT_EQ(controller(*scene).depth(), first.depth);
}

// A block 1.5 mm beside the needle's axis: missed, unless the margin (the needle's radius, say)
// reaches it.
TEST_F(NeedleInsertionControllerTest, MissesAnObstacleBesideItsPathUnlessWithinTheMargin) {
  const testing::NodeContent beside =
      box("rib", Vec3(kLength + 0.005, 0.0015, -0.005), Vec3(kLength + 0.015, 0.0115, 0.005));
  auto miss = needle({{"speed", 0.04}, {"maxDepth", 0.03}, {"obstacles", "@/rib/surface"}}, beside);
  insert(*miss, 200);
  EXPECT_EQ(controller(*miss).status(), InsertionStatus::kMaximalDepth);
  EXPECT_FALSE(controller(*miss).obstacleHit());
  EXPECT_GT(frames(*miss).back().center.x(), kLength + 0.015) << "the tip went past the block";

  auto touch = needle({{"speed", 0.04},
                       {"maxDepth", 0.03},
                       {"obstacles", "@/rib/surface"},
                       {"obstacleMargin", 0.002}},
                      beside);
  insert(*touch, 200);
  ASSERT_EQ(controller(*touch).status(), InsertionStatus::kHitObstacle);
  const auto& hit = *controller(*touch).obstacleHit();
  EXPECT_NEAR(hit.point.y(), 0.0015, 1e-12) << "on the block's side";
  EXPECT_NEAR(hit.shaft_point.y(), 0.0, 1e-6) << "on the axis";
  EXPECT_LE((hit.point - hit.shaft_point).norm(), 0.002 + 1e-12);
  // Within 2 mm once the tip is 1.32 mm before the block's near edge (5 mm ahead at the start).
  EXPECT_NEAR(controller(*touch).depth(), 0.005 - std::sqrt(0.002 * 0.002 - 0.0015 * 0.0015),
              0.001);
}

TEST_F(NeedleInsertionControllerTest, NamesTheObstacleItMetAmongSeveral) {
  const testing::NodeContent beside =
      box("beside", Vec3(kLength, 0.01, -0.005), Vec3(kLength + 0.05, 0.02, 0.005));
  const testing::NodeContent ahead =
      box("ahead", Vec3(kLength + 0.01, -0.005, -0.005), Vec3(kLength + 0.02, 0.005, 0.005));
  auto scene =
      needle({{"speed", 0.04}, {"maxDepth", 0.05}, {"obstacles", "@/beside/surface  @/ahead"}},
             [&](SceneNodeBuilder& root) {
               beside(root);
               ahead(root);
             });
  const auto& c = controller(*scene);
  ASSERT_EQ(c.obstacles().size(), 2u);
  EXPECT_EQ(c.obstacles()[0]->path(), "/beside/surface") << "in the attribute's order";
  EXPECT_EQ(c.obstacles()[1]->path(), "/ahead/surface") << "a node stands for its state";
  insert(*scene, 200);
  ASSERT_EQ(c.status(), InsertionStatus::kHitObstacle);
  EXPECT_EQ(c.obstacleHit()->obstacle, 1u);
  EXPECT_EQ(c.obstacleHit()->path, "/ahead/surface");
  EXPECT_STREQ(components::insertionStatusName(c.status()), "hit obstacle");
}

// The shipped ribs (scenes/meshes/ribs.msh, `haystack mesh ribs`) with a needle along -z from
// above the skin, as in scenes/insertion/needle_wall_liver.scn (no tissue here): the scene's
// entry point (2.1, 1.7) mm passes between nothing; entered at y = 6 cm, the needle meets the
// middle rib's top.
class ShippedRibsTest : public NeedleInsertionControllerTest {
 protected:
  std::unique_ptr<Scene> ribsScene(double x, double y) {
    const Vec3 tip(x, y, 0.005);
    return needle(
        {{"speed", 0.04}, {"maxDepth", 0.08}, {"obstacles", "@/Ribs/surface"}},
        [](SceneNodeBuilder& root) {
          SceneNodeBuilder& ribs = root.child("Ribs");
          ribs.add("MeshGmshLoader", "loader")
              .set("filename", std::string(HAYSTACK_SCENES_DIR) + "/meshes/ribs.msh");
          ribs.add("MeshTopology").set("src", "@loader");
          ribs.add("MechanicalObject", "surface").set("src", "@loader");
        },
        &tip);
  }
};

TEST_F(ShippedRibsTest, TheScenesEntryPointMissesThem) {
  auto scene = ribsScene(0.0021, 0.0017);
  insert(*scene, 300);
  EXPECT_EQ(controller(*scene).status(), InsertionStatus::kMaximalDepth);
  EXPECT_FALSE(controller(*scene).obstacleHit());
  EXPECT_LT(frames(*scene).back().center.z(), -0.07) << "the tip went below the wall";
}

TEST_F(ShippedRibsTest, AnEntryAtSixCentimetresMeetsTheMiddleRib) {
  auto scene = ribsScene(0.0021, 0.06);
  insert(*scene, 300);
  ASSERT_EQ(controller(*scene).status(), InsertionStatus::kHitObstacle);
  const auto& hit = *controller(*scene).obstacleHit();
  // The middle rib's centreline at x = 0: 14.75 cm from the wall's axis (y, z) = (0, -16 cm),
  // at the angle asin(3.9 / 14.75) + 2.25 / 14.75 from +z; the tube's radius is 5 mm.
  const double radius = 0.1475, angle = std::asin(0.039 / radius) + 0.0225 / radius;
  const double yc = radius * std::sin(angle), zc = radius * std::cos(angle) - 0.16;
  const double top = zc + std::sqrt(0.005 * 0.005 - (0.06 - yc) * (0.06 - yc));
  EXPECT_NEAR(hit.point.z(), top, 2e-4) << "the 16-sided section is within 0.1 mm of a circle";
  EXPECT_NEAR(hit.point.y(), 0.06, 1e-4);
  EXPECT_NEAR(controller(*scene).depth(), 0.005 - top, 0.001);
  EXPECT_LT(hit.from_tip, 0.04 * 0.01 * 1.1);
}

TEST_F(NeedleInsertionControllerTest, RejectsObstaclesWithoutAValidSurface) {
  const std::string out_of_range = loadError(
      "<Node name=\"root\"><Node name=\"Ribs\"><MechanicalObject name=\"surface\" "
      "position=\"0 0 0  1 0 0  0 1 0\"/><MeshTopology triangles=\"0 1 3\"/></Node>\n"
      "<MechanicalObject template=\"Rigid3d\" position=\"0 0 0 0 0 0 1  1 0 0 0 0 0 1\"/>\n"
      "<NeedleInsertionController obstacles=\"@Ribs/surface\"/></Node>");
  EXPECT_NE(out_of_range.find("bad.scn:3: error: NeedleInsertionController "
                              "'needleInsertionController': attribute 'obstacles': the triangles "
                              "of /Ribs/meshTopology refer to point 3 of 3 in /Ribs/surface"),
            std::string::npos)
      << out_of_range;
  const std::string dangling = loadError(
      "<Node name=\"root\"><Node name=\"Ribs\"><MechanicalObject name=\"surface\" "
      "position=\"0 0 0  1 0 0  0 1 0\"/><MeshTopology triangles=\"0 1 2\"/></Node>\n"
      "<MechanicalObject template=\"Rigid3d\" position=\"0 0 0 0 0 0 1  1 0 0 0 0 0 1\"/>\n"
      "<NeedleInsertionController obstacles=\"@Ribs/surface @Spine/surface\"/></Node>");
  EXPECT_NE(dangling.find("bad.scn:3: error: NeedleInsertionController "
                          "'needleInsertionController': attribute 'obstacles': no component "
                          "\"Spine/surface\" for link \"@Spine/surface\""),
            std::string::npos)
      << dangling;
  const std::string margin = loadError(
      "<Node name=\"root\"><MechanicalObject template=\"Rigid3d\" position=\"0 0 0 0 0 0 1  "
      "1 0 0 0 0 0 1\"/>\n<NeedleInsertionController obstacleMargin=\"-0.001\"/></Node>");
  EXPECT_NE(margin.find("attribute 'obstacleMargin'"), std::string::npos) << margin;
  const std::string two_targets = loadError(
      "<Node name=\"root\"><Node name=\"A\"><MechanicalObject name=\"surface\" "
      "position=\"0 0 0  1 0 0  0 1 0\"/><MeshTopology triangles=\"0 1 2\"/></Node>\n"
      "<MechanicalObject template=\"Rigid3d\" position=\"0 0 0 0 0 0 1  1 0 0 0 0 0 1\"/>\n"
      "<NeedleInsertionController target=\"@A/surface @A/surface\"/></Node>");
  EXPECT_NE(two_targets.find("bad.scn:3: error: NeedleInsertionController "
                             "'needleInsertionController': attribute 'target': takes one link, "
                             "got 2 (\"@A/surface @A/surface\")"),
            std::string::npos)
      << two_targets;
}

}  // namespace
}  // namespace haystack
