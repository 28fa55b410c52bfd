// URDFNeedleGuide places the needle from the joint values of a URDF guide
// (scenes/needle/needle_guide.urdf): the entry point, the two angles and the depth; the needle's
// radius and length come from its link's cylinder. Editing a joint value then Scene::reinit()
// moves the needle, and the insertion controller then pushes along the new axis.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "components/controller/needle_insertion_controller.h"
#include "components/controller/urdf_needle_guide.h"
#include "framework/base_mechanical_state.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

using components::NeedleInsertionController;
using components::URDFNeedleGuide;

const std::string kGuideFile = std::string(HAYSTACK_SCENES_DIR) + "/needle/needle_guide.urdf";
constexpr double kLength = 0.17;      // m, the shipped needle
constexpr double kRadius = 0.000635;  // m, 18 G

/// The insertion direction of the shipped guide, base to tip.
Vec3 insertionDirection(double azimuth, double tilt) {
  return Vec3(std::sin(tilt) * std::cos(azimuth), std::sin(tilt) * std::sin(azimuth),
              -std::cos(tilt));
}

using testing::lineOf;

/// Adds a URDFNeedleGuide named "guide" reading `file`.
SceneComponentBuilder& addGuide(SceneNodeBuilder& node, const std::string& file = kGuideFile) {
  return node.add("URDFNeedleGuide", "guide").set("filename", file);
}

/// A scene of a node "Needle" with `content` under a bare root.
SceneGraphBuilder needleScene(const testing::NodeContent& content) {
  SceneGraphBuilder scene;
  content(scene.root().child("Needle"));
  return scene;
}

class URDFNeedleGuideTest : public testing::DiagnosticsTest {
 protected:
  /// A needle node placed by a guide with `attributes`; with `simulated`, a free needle (no
  /// gravity) with its beams, its base held and driven by an insertion controller at 4 cm/s.
  std::unique_ptr<Scene> guided(const SceneAttributes& attributes, bool simulated = false,
                                const std::string& file = kGuideFile) {
    return load(guidedScene(attributes, simulated, file), "guide.scn");
  }
  static SceneGraphBuilder guidedScene(const SceneAttributes& attributes, bool simulated = false,
                                       const std::string& file = kGuideFile,
                                       const SceneValue& beam_radius = "@guide.radius") {
    SceneGraphBuilder scene;
    scene.root().set("dt", 0.01).set("gravity", Vec3(0, 0, 0));
    SceneNodeBuilder& needle = scene.root().child("Needle");
    // The filename last: a long path wraps onto a line of its own, leaving the other attributes
    // on the element's line (the line of messages about them) wherever the checkout is.
    needle.add("URDFNeedleGuide", "guide").set(attributes).set("filename", file);
    needle.add("MechanicalObject", "frames")
        .set("template", "Rigid3d")
        .set("position", "@guide.position");
    if (simulated) {
      needle.add("MeshTopology", "lines").set("lines", "@guide.edges");
      // kg; vertexMass is SOFA's "mass volume I" of a frame, I per unit mass (m²)
      needle.add("UniformMass")
          .set("totalMass", 0.001389)
          .set("vertexMass",
               std::vector<double>{1, 1, 2.016e-7, 0, 0, 0, 6.12e-6, 0, 0, 0, 6.12e-6});
      needle.add("FixedConstraint").set("indices", 0);
      needle.add("BeamFEMForceField", "beams")
          .set("radius", beam_radius)
          .set("youngModulus", 7.5e10)
          .set("poissonRatio", 0.3);
      needle.add("NeedleInsertionController", "controller").set("speed", 0.04).set("maxDepth", 0.1);
      needle.add("EulerImplicitSolver").set("rayleighMass", 1);
      needle.add("SparseLDLSolver");
    }
    return scene;
  }
  static URDFNeedleGuide& guide(Scene& s) {
    return *dynamic_cast<URDFNeedleGuide*>(s.root().findComponent("/Needle/guide"));
  }
  static Rigid3State& frames(Scene& s) {
    return *dynamic_cast<Rigid3State*>(s.root().findComponent("/Needle/frames"));
  }
  static NeedleInsertionController& controller(Scene& s) {
    return *dynamic_cast<NeedleInsertionController*>(s.root().findComponent("/Needle/controller"));
  }
  /// Checks that the needle's frames lie along `direction` with their tip at `tip`, evenly
  /// spaced over the needle's length, all with their x axis along the shaft, and that the
  /// mechanical object's current and rest positions are the guide's.
  static void expectNeedle(Scene& s, const Vec3& tip, const Vec3& direction, double tol = 1e-12) {
    const auto& x = frames(s).x();
    ASSERT_EQ(x.size(), 21u);
    for (std::size_t i = 0; i < x.size(); ++i) {
      const Vec3 expected = tip - (kLength * double(20 - i) / 20) * direction;
      EXPECT_LT((x[i].center - expected).norm(), tol)
          << "frame " << i << ": " << x[i].center.transpose();
      EXPECT_LT((x[i].orientation * Vec3::UnitX() - direction).norm(), tol) << "frame " << i;
      EXPECT_NEAR(x[i].orientation.norm(), 1.0, 1e-15);
      EXPECT_EQ(x[i], frames(s).x0()[i]) << "rest position " << i;
      EXPECT_EQ(x[i], guide(s).position()->at(i));
    }
    EXPECT_LT((guide(s).tip() - tip).norm(), tol);
    EXPECT_LT((guide(s).direction() - direction).norm(), tol);
  }
  /// The shipped guide with `from` replaced by `to`, written to a scratch file.
  static std::string editedGuide(const std::string& name, const std::string& from,
                                 const std::string& to) {
    std::string text = testing::readFile(kGuideFile);
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    const std::string path =
        testing::scratchDir("urdf_needle_guide_" + name) + "/" + name + ".urdf";
    std::ofstream(path) << text;
    return path;
  }
};

TEST_F(URDFNeedleGuideTest, ZeroJointsPutTheNeedleAlongMinusZWithItsTipAtTheOrigin) {
  auto scene = guided({});
  expectNeedle(*scene, Vec3::Zero(), -Vec3::UnitZ());
  const auto& x = frames(*scene).x();
  EXPECT_NEAR(x.front().center.z(), 0.17, 1e-12) << "the base, 17 cm above";
  EXPECT_NEAR((x[1].center - x[0].center).norm(), 0.0085, 1e-12);
  // The scene's needle convention: frames turned by 90 degrees about y (x along -z).
  const Quat expected(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitY()));
  for (const auto& f : x) EXPECT_LT((f.orientation.coeffs() - expected.coeffs()).norm(), 1e-12);
  EXPECT_EQ(guide(*scene).radius(), kRadius);
  EXPECT_EQ(guide(*scene).length(), kLength);
  EXPECT_EQ(guide(*scene).jointValue("tilt"), 0.0);
  EXPECT_TRUE(std::isnan(guide(*scene).jointValue("elbow")));
  // The chain as read: six movable joints, root "patient".
  const auto& model = *guide(*scene).model();
  EXPECT_EQ(model.root_link, "patient");
  ASSERT_EQ(model.movableJoints().size(), 6u);
  EXPECT_EQ(model.movableJoints()[3]->name, "azimuth");
  EXPECT_EQ(guide(*scene).base(), x.front().center);
}

TEST_F(URDFNeedleGuideTest, EntryXMovesEveryFrameByItsValue) {
  auto zero = guided({});
  auto moved = guided({{"jointNames", "entry_x"}, {"jointValues", 0.03}});
  for (std::size_t i = 0; i < 21; ++i) {
    const Vec3 d = frames(*moved).x()[i].center - frames(*zero).x()[i].center;
    EXPECT_LT((d - Vec3(0.03, 0, 0)).norm(), 1e-12) << "frame " << i;
    EXPECT_EQ(frames(*moved).x()[i].orientation.coeffs(),
              frames(*zero).x()[i].orientation.coeffs());
  }
  // y and z likewise: the entry point is where the tip goes.
  auto entry = guided({{"jointNames", "entry_y entry_z entry_x"},
                       {"jointValues", std::vector<double>{-0.02, 0.015, 0.01}}});
  expectNeedle(*entry, Vec3(0.01, -0.02, 0.015), -Vec3::UnitZ());
}

TEST_F(URDFNeedleGuideTest, AzimuthAndTiltTurnTheAxisAboutTheEntryPoint) {
  const Vec3 entry(0.0021, 0.0017, -0.01);
  for (const auto& [azimuth, tilt] : std::vector<std::pair<double, double>>{
           {0, 0.3}, {M_PI / 2, 0.3}, {-2.5, 1.2}, {0.7, -0.4}, {M_PI, 0.2}, {1.0, 0}}) {
    const std::vector<double> values = {entry.x(), entry.y(), entry.z(), azimuth, tilt};
    auto scene =
        guided({{"jointNames", "entry_x entry_y entry_z azimuth tilt"}, {"jointValues", values}});
    SCOPED_TRACE(SceneValue(values).text());
    expectNeedle(*scene, entry, insertionDirection(azimuth, tilt));
  }
  // A positive tilt at azimuth 0 sends the tip towards +x.
  auto scene = guided({{"jointNames", "tilt"}, {"jointValues", 0.5}});
  EXPECT_GT(guide(*scene).direction().x(), 0.4);
  EXPECT_LT(frames(*scene).x().front().center.x(), -0.05) << "and the base leans back towards -x";
}

TEST_F(URDFNeedleGuideTest, DepthMovesTheTipAlongTheAxisAndTheStandoffBack) {
  const Vec3 v = insertionDirection(0.4, 0.25);
  auto deep = guided({{"jointNames", "azimuth tilt depth"},
                      {"jointValues", std::vector<double>{0.4, 0.25, 0.03}}});
  expectNeedle(*deep, 0.03 * v, v);
  auto before = guided({{"jointNames", "azimuth tilt depth"},
                        {"jointValues", std::vector<double>{0.4, 0.25, -0.01}}});
  expectNeedle(*before, -0.01 * v, v);
  auto standoff = guided({{"jointNames", "azimuth tilt depth"},
                          {"jointValues", std::vector<double>{0.4, 0.25, 0.03}},
                          {"standoff", 0.005}});
  expectNeedle(*standoff, 0.025 * v, v);
  // All six in chain order, without names.
  auto all = guided({{"jointValues", std::vector<double>{0.01, 0.02, 0.03, 0.4, 0.25, 0.03}}});
  expectNeedle(*all, Vec3(0.01, 0.02, 0.03) + 0.03 * v, v);
  EXPECT_EQ(guide(*all).jointValue("depth"), 0.03);
}

TEST_F(URDFNeedleGuideTest, OutputsFeedTheTopologyAndTheBeams) {
  auto scene = guided({{"nbFrames", 11}}, false);
  EXPECT_EQ(frames(*scene).x().size(), 11u);
  EXPECT_NEAR((frames(*scene).x()[1].center - frames(*scene).x()[0].center).norm(), 0.017, 1e-12);
  auto simulated = guided({}, true);
  const auto* beams = simulated->root().findComponent("/Needle/beams");
  ASSERT_NE(beams, nullptr);
  EXPECT_EQ(beams->findField("radius")->print(), "0.000635");
  EXPECT_EQ(
      simulated->root().findComponent("/Needle/lines")->findField("edges")->print().substr(0, 11),
      "0 1 1 2 2 3");
}

// The planner's loop: set joint values, reinit, insert; the controller pushes the base from
// its new start along the new axis at its speed, and reset returns to the new pose.
TEST_F(URDFNeedleGuideTest, EditingJointValuesThenReinitMovesTheNeedleAndTheInsertionAxis) {
  auto scene = guided({{"jointNames", "entry_x entry_y"},
                       {"jointValues", std::vector<double>{0.0021, 0.0017}},
                       {"standoff", 0.005}},
                      true);
  const Vec3 entry(0.0021, 0.0017, 0);
  expectNeedle(*scene, entry + Vec3(0, 0, 0.005), -Vec3::UnitZ());
  scene->step(5);
  EXPECT_NEAR(frames(*scene).x()[0].center.z(), 0.175 - 0.04 * 0.05, 1e-12);

  URDFNeedleGuide& g = guide(*scene);
  g.setJointValue("azimuth", 0.6);
  g.setJointValue("tilt", 0.35);
  g.setJointValue("entry_x", 0.03);
  scene->reinit();
  const Vec3 v = insertionDirection(0.6, 0.35);
  const Vec3 tip = Vec3(0.03, 0.0017, 0) - 0.005 * v;
  expectNeedle(*scene, tip, v);
  EXPECT_EQ(g.jointValue("entry_x"), 0.03);
  EXPECT_EQ(g.jointValue("entry_y"), 0.0017) << "kept";
  EXPECT_EQ(controller(*scene).depth(), 0.0);

  const Vec3 start = frames(*scene).x()[0].center;
  scene->step(10);
  EXPECT_LT((frames(*scene).x()[0].center - (start + 0.04 * 0.1 * v)).norm(), 1e-12)
      << "the base, 4 mm along the new axis";
  // The free needle follows its base, straight: the tip moved as much along the axis.
  EXPECT_LT((frames(*scene).x().back().center - (tip + 0.004 * v)).norm(), 1e-6);
  scene->reset();
  expectNeedle(*scene, tip, v);
  // Implicit lists (every joint, chain order) become explicit on the first edit.
  auto implicit = guided({{"jointValues", std::vector<double>{0.01, 0, 0, 0, 0, 0}}});
  guide(*implicit).setJointValue("depth", 0.02);
  implicit->reinit();
  expectNeedle(*implicit, Vec3(0.01, 0, -0.02), -Vec3::UnitZ());
}

TEST_F(URDFNeedleGuideTest, AnEditOutsideTheLimitsIsAnErrorAtReinit) {
  auto scene = guided({});
  guide(*scene).setJointValue("tilt", 2.0);
  expectDiagnostic("attribute 'jointValues': joint 'tilt' = 2 rad is outside its limits");
  EXPECT_THROW(scene->reinit(), SceneError);
}

TEST_F(URDFNeedleGuideTest, InstancesShareTheParsedChain) {
  const auto description = guidedScene({}).description("guide.scn");
  SceneOptions options;
  options.resources = std::make_shared<ResourceCache>();
  auto a = instantiateScene(description, testing::testFactory(), options);
  auto b = instantiateScene(description, testing::testFactory(), options);
  EXPECT_EQ(guide(*a).model(), guide(*b).model());
}

// The shipped example: the guide's pose (30 degrees of heading, 15 from the vertical, the tip
// 5 mm before the entry point), then 5 cm along that axis.
TEST_F(URDFNeedleGuideTest, TheExampleSceneInsertsAlongTheGuidesAxis) {
  auto scene = loadScene(std::string(HAYSTACK_SCENES_DIR) + "/examples/needle_guide.scn",
                         testing::testFactory());
  const double azimuth = M_PI / 6, tilt = M_PI / 12;
  const Vec3 v = insertionDirection(azimuth, tilt);
  const Vec3 tip = Vec3(0.0021, 0.0017, 0) - 0.005 * v;
  expectNeedle(*scene, tip, v);
  const Vec3 start = frames(*scene).x()[0].center;
  scene->step(130);
  EXPECT_EQ(controller(*scene).status(), components::InsertionStatus::kMaximalDepth);
  EXPECT_LT((frames(*scene).x()[0].center - (start + 0.05 * v)).norm(), 1e-12);
  EXPECT_LT((frames(*scene).x().back().center - (tip + 0.05 * v)).norm(), 1e-6) << "straight";
}

// Errors in the scene's use of the guide, each with the component, the attribute and, for
// what is in the URDF, its file and line.
TEST_F(URDFNeedleGuideTest, BadJointSettingsAreErrors) {
  const std::string urdf = testing::readFile(kGuideFile);
  auto error = [&](const SceneAttributes& attributes) {
    return loadError(guidedScene(attributes));
  };
  auto expectIn = [](const std::string& text, const std::string& part) {
    EXPECT_NE(text.find(part), std::string::npos) << "expected: " << part << "\ngot: " << text;
  };
  const std::string at = "bad.scn:4: error: URDFNeedleGuide 'guide': ";
  expectIn(error({{"jointNames", "entry_q"}, {"jointValues", 0}}),
           at + "attribute 'jointNames': no joint \"entry_q\" in " + kGuideFile +
               " (did you mean \"entry_x\"?)");
  expectIn(error({{"jointNames", "shoulder"}, {"jointValues", 0}}),
           at + "attribute 'jointNames': no joint \"shoulder\" in " + kGuideFile +
               " (the movable joints of its chain: entry_x, entry_y, entry_z, azimuth, tilt, "
               "depth)");
  expectIn(error({{"jointNames", "tilt tilt"}, {"jointValues", std::vector<double>{0, 0.1}}}),
           at + "attribute 'jointNames': joint 'tilt' is listed twice");
  expectIn(error({{"jointNames", "entry_x entry_y"}, {"jointValues", 0.1}}),
           at + "attribute 'jointValues': expected 2 values, one per joint in jointNames, got 1");
  expectIn(error({{"jointValues", std::vector<double>{0.1, 0, 0}}}),
           at + "attribute 'jointValues': expected 6 values, one per movable joint of the chain "
                "to link 'needle' (entry_x, entry_y, entry_z, azimuth, tilt, depth), got 3");
  expectIn(error({{"jointNames", "entry_x"}, {"jointValues", 0.3}}),
           at +
               "attribute 'jointValues': joint 'entry_x' = 0.3 m is outside its limits [-0.25, "
               "0.25] m (" +
               kGuideFile + ":" + std::to_string(lineOf(urdf, "<joint name=\"entry_x\"")) + ")");
  expectIn(error({{"jointNames", "depth"}, {"jointValues", -0.06}}),
           at + "attribute 'jointValues': joint 'depth' = -0.06 m is outside its limits");
  expectIn(error({{"needleLink", "neddle"}}),
           at + "attribute 'needleLink': " + kGuideFile +
               ": no link \"neddle\" (did you mean \"needle\"?)");
  expectIn(error({{"needleLink", "tilt_link"}}),
           at + "attribute 'needleLink': " + kGuideFile + ":" +
               std::to_string(lineOf(urdf, "<link name=\"tilt_link\"")) +
               ": link 'tilt_link' has no cylinder geometry");
  expectIn(error({{"nbFrames", 1}}), at + "attribute 'nbFrames': expected at least 2 frames");
  expectIn(error({{"standoff", -0.01}}), at + "attribute 'standoff': expected a non-negative");
  expectIn(error({{"radius", 0.0005}}),
           at + "attribute 'radius': is an output, computed from the URDF: it cannot be given");
  // A joint named in the file but off the chain, and a fixed one on it.
  const std::string branch = editedGuide(
      "branch", "</robot>",
      "<link name=\"camera\"/><joint name=\"camera_mount\" type=\"revolute\"><parent "
      "link=\"patient\"/><child link=\"camera\"/><limit lower=\"0\" upper=\"1\" effort=\"1\" "
      "velocity=\"1\"/></joint>\n</robot>");
  expectIn(
      loadError(guidedScene({{"jointNames", "camera_mount"}, {"jointValues", 0}}, false, branch)),
      at + "attribute 'jointNames': joint 'camera_mount' of " + branch +
          " does not move link 'needle' (its chain: entry_x, entry_y, entry_z, azimuth, "
          "tilt, depth)");
  const std::string fixed = editedGuide("fixed", "name=\"entry_z\" type=\"prismatic\"",
                                        "name=\"entry_z\" type=\"fixed\"");
  expectIn(loadError(guidedScene({{"jointNames", "entry_z"}, {"jointValues", 0}}, false, fixed)),
           at + "attribute 'jointNames': joint 'entry_z' (" + fixed + ":" +
               std::to_string(lineOf(urdf, "<joint name=\"entry_z\"")) +
               ") is fixed: it takes no value");
  // A joint left out whose limits exclude 0.
  const std::string raised = editedGuide("raised", "lower=\"-0.25\" upper=\"0.25\" effort=\"10\"",
                                         "lower=\"0.05\" upper=\"0.25\" effort=\"10\"");
  expectIn(loadError(guidedScene({}, false, raised)),
           at +
               "attribute 'jointNames': joint 'entry_x' is not given a value and its limits "
               "[0.05, 0.25] m (" +
               raised + ":" + std::to_string(lineOf(urdf, "<joint name=\"entry_x\"")) +
               ") exclude 0: list it with a value");
}

TEST_F(URDFNeedleGuideTest, BadURDFFilesAreErrorsWithTheirLine) {
  const std::string urdf = testing::readFile(kGuideFile);
  const std::string at = "bad.scn:4: error: URDFNeedleGuide 'guide': attribute 'filename': ";
  auto expectIn = [](const std::string& text, const std::string& part) {
    EXPECT_NE(text.find(part), std::string::npos) << "expected: " << part << "\ngot: " << text;
  };
  expectIn(loadError(guidedScene({}, false, "/nonexistent/guide.urdf")),
           at + "cannot find the URDF file \"/nonexistent/guide.urdf\"");
  expectIn(loadError(guidedScene({}, false, "no_such_guide.urdf")),
           at + "cannot find the URDF file \"no_such_guide.urdf\" (looked in the working "
                "directory ");
  const std::string dir = testing::scratchDir("urdf_needle_guide_directory");
  expectIn(loadError(guidedScene({}, false, dir)),
           at + "\"" + dir + "\" is a directory, expected a URDF file");
  // urdfdom's own messages, with the line of the joint they name.
  const std::string no_velocity = editedGuide(
      "no_velocity", "<limit lower=\"-0.25\" upper=\"0.25\" effort=\"10\" velocity=\"0.1\"/>",
      "<limit lower=\"-0.25\" upper=\"0.25\" effort=\"10\"/>");
  expectIn(loadError(guidedScene({}, false, no_velocity)),
           at + no_velocity + ":" + std::to_string(lineOf(urdf, "<joint name=\"entry_x\"")) +
               ": not a valid URDF: joint limit: no velocity; Could not parse limit element for "
               "joint [entry_x]");
  // urdfdom drops a collision it cannot read and carries on: still an error here.
  const std::string bad_radius =
      editedGuide("bad_radius",
                  "<cylinder radius=\"0.000635\" length=\"0.17\"/></geometry>\n"
                  "    </collision>",
                  "<cylinder radius=\"thin\" length=\"0.17\"/></geometry>\n    </collision>");
  expectIn(loadError(guidedScene({}, false, bad_radius)),
           at + bad_radius + ":" + std::to_string(lineOf(urdf, "<link name=\"needle\"")) +
               ": not a valid URDF: radius [thin] is not a valid float");
  const std::string unclosed = editedGuide("unclosed", "</robot>", "");
  expectIn(loadError(guidedScene({}, false, unclosed)), at + unclosed + ":");
  expectIn(loadError(guidedScene({}, false, unclosed)), ": not a valid URDF: malformed XML: ");
  const std::string not_robot = testing::scratchDir("urdf_needle_guide_not_robot") + "/sdf.urdf";
  std::ofstream(not_robot) << "<?xml version=\"1.0\"?>\n<sdf version=\"1.6\">\n</sdf>\n";
  expectIn(loadError(guidedScene({}, false, not_robot)),
           at + not_robot + ":2: not a valid URDF: the root element is <sdf>, expected <robot>");
  const std::string floating = editedGuide("floating", "name=\"azimuth\" type=\"revolute\"",
                                           "name=\"azimuth\" type=\"floating\"");
  expectIn(loadError(guidedScene({}, false, floating)),
           at + floating + ":" + std::to_string(lineOf(urdf, "<joint name=\"azimuth\"")) +
               ": joint 'azimuth' is floating: the needle's chain may hold fixed, prismatic, "
               "revolute and continuous joints only");
  const std::string mimic =
      editedGuide("mimic", "<child link=\"entry_y_carriage\"/>",
                  "<child link=\"entry_y_carriage\"/><mimic joint=\"entry_x\"/>");
  expectIn(loadError(guidedScene({}, false, mimic)),
           at + mimic + ":" + std::to_string(lineOf(urdf, "<joint name=\"entry_y\"")) +
               ": joint 'entry_y' mimics joint 'entry_x': mimic joints are not supported");
  const std::string inverted =
      editedGuide("inverted", "lower=\"-0.05\" upper=\"0.17\"", "lower=\"0.17\" upper=\"-0.05\"");
  expectIn(loadError(guidedScene({}, false, inverted)),
           at + inverted + ":" + std::to_string(lineOf(urdf, "<joint name=\"depth\"")) +
               ": joint 'depth' has its lower limit 0.17 above its upper limit -0.05");
  const std::string zero_axis =
      editedGuide("zero_axis", "<axis xyz=\"0 -1 0\"/>", "<axis xyz=\"0 0 0\"/>");
  expectIn(loadError(guidedScene({}, false, zero_axis)),
           at + zero_axis + ":" + std::to_string(lineOf(urdf, "<joint name=\"tilt\"")) +
               ": joint 'tilt' has a zero axis");
  const std::string flat =
      editedGuide("flat",
                  "<collision>\n      <origin xyz=\"0 0 -0.085\" rpy=\"0 0 0\"/>\n      "
                  "<geometry><cylinder radius=\"0.000635\" length=\"0.17\"/>",
                  "<collision>\n      <origin xyz=\"0 0 -0.085\" rpy=\"0 0 0\"/>\n      "
                  "<geometry><cylinder radius=\"0\" length=\"0.17\"/>");
  expectIn(
      loadError(guidedScene({}, false, flat)),
      "attribute 'needleLink': " + flat + ":" +
          std::to_string(lineOf(
              urdf,
              "<cylinder radius=\"0.000635\" length=\"0.17\"/></geometry>\n    </collision>")) +
          ": the cylinder of link 'needle' has radius 0 m and length 0.17 m: both must be "
          "positive");
}

TEST_F(URDFNeedleGuideTest, TheNeedleMustBeRigidTakeTheGuidesFramesAndHaveItsRadius) {
  auto expectIn = [](const std::string& text, const std::string& part) {
    EXPECT_NE(text.find(part), std::string::npos) << "expected: " << part << "\ngot: " << text;
  };
  const std::string at = "bad.scn:4: error: URDFNeedleGuide 'guide': ";
  // The beams' radius differs from the cylinder's.
  expectIn(
      loadError(guidedScene({}, true, kGuideFile, 0.0005)),
      at +
          "the needle's radius differs: 0.0005 m in BeamFEMForceField /Needle/beams, "
          "0.000635 m in the cylinder of link 'needle' (" +
          kGuideFile + ":" +
          std::to_string(lineOf(
              testing::readFile(kGuideFile),
              "<cylinder radius=\"0.000635\" length=\"0.17\"/></geometry>\n    </collision>")) +
          "); write radius=\"@guide.radius\" on the force field");
  // The same number is fine.
  auto same = load(guidedScene({}, true, kGuideFile, 0.000635));
  EXPECT_EQ(guide(*same).radius(), 0.000635);

  expectIn(loadError(needleScene([](SceneNodeBuilder& needle) {
             addGuide(needle);
             needle.add("MechanicalObject", "frames")
                 .set("template", "Rigid3d")
                 .set("position", std::vector<double>{0, 0, 0, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0, 1});
           })),
           at + "attribute 'needle': /Needle/frames does not take its frames from this guide: "
                "write position=\"@guide.position\" on it");
  expectIn(loadError(needleScene([](SceneNodeBuilder& needle) {
             addGuide(needle);
             needle.add("MechanicalObject", "points")
                 .set("position", std::vector<Vec3>{{0, 0, 0}, {0, 0, 1}});
           })),
           at + "attribute 'needle': the mechanical state /Needle/points is Vec3d, expected "
                "Rigid3d (the needle's frames)");
  expectIn(loadError(needleScene([](SceneNodeBuilder& needle) {
             needle.add("MechanicalObject", "frames")
                 .set("template", "Rigid3d")
                 .set("position", "@guide.position");
             addGuide(needle);
           })),
           "bad.scn:5: error: URDFNeedleGuide 'guide': put this URDFNeedleGuide before "
           "/Needle/frames in the scene: the MechanicalObject copies the guide's frames at its "
           "own init");
  // The guide alone (no needle in its node) just computes the frames.
  SceneGraphBuilder alone_scene;
  addGuide(alone_scene.root());
  auto alone = load(alone_scene);
  EXPECT_EQ(alone->root().get<URDFNeedleGuide>()->position()->size(), 21u);
}

}  // namespace
}  // namespace haystack
