// `haystack plan` as a user meets it: its bad inputs (a scene without a planning problem, a
// target outside the body, an empty insertion zone, an unknown method, a budget of 0) get a
// clear error and a non-zero exit.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "tests/test_support.h"

namespace haystack {
namespace {

std::string numbers(const std::vector<double>& v) {
  std::string out;
  for (double x : v) out += (out.empty() ? "" : " ") + std::to_string(x);
  return out;
}

/// A small planning scene: a flat skin (z = 0, 20 cm square), an octahedral target at depth
/// `target_z` (m, negative inside), optionally a bone plate covering the whole skin 1 cm under
/// it, and the needle on its guide; no tissue (the static phase is all these tests need).
std::string planningScene(double target_z, bool plate) {
  const std::string urdf = std::string(HAYSTACK_SCENES_DIR) + "/needle/needle_guide.urdf";
  std::vector<double> skin, target, bone;
  std::string skin_triangles;
  const int n = 10;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      skin.insert(skin.end(), {-0.1 + 0.02 * i, -0.1 + 0.02 * j, 0.0});
      if (i < n && j < n) {
        const int a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
        skin_triangles += std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(d) +
                          " " + std::to_string(a) + " " + std::to_string(d) + " " +
                          std::to_string(c) + " ";
      }
    }
  const double r = 0.01;
  target = {r, 0,  target_z, -r, 0, target_z,     0, r, target_z,
            0, -r, target_z, 0,  0, target_z + r, 0, 0, target_z - r};
  const std::string target_triangles = "0 2 4 2 1 4 1 3 4 3 0 4 2 0 5 1 2 5 3 1 5 0 3 5";
  bone = {-0.2, -0.2, -0.01, 0.2, -0.2, -0.01, 0.2, 0.2, -0.01, -0.2, 0.2, -0.01};
  std::string xml = R"(<Node name="root" dt="0.01" gravity="0 0 0">
  <FreeMotionAnimationLoop/>
  <GenericConstraintSolver/>
  <Node name="Skin">
    <MeshTopology name="topology" position=")" +
                    numbers(skin) + R"(" triangles=")" + skin_triangles + R"("/>
    <MechanicalObject name="surface" template="Vec3d"/>
  </Node>
  <Node name="Tumour">
    <MeshTopology name="topology" position=")" +
                    numbers(target) + R"(" triangles=")" + target_triangles + R"("/>
    <MechanicalObject name="surface" template="Vec3d"/>
  </Node>
)";
  if (plate)
    xml += R"(  <Node name="Bone">
    <MeshTopology name="topology" position=")" +
           numbers(bone) + R"(" triangles="0 1 2 0 2 3"/>
    <MechanicalObject name="surface" template="Vec3d"/>
  </Node>
)";
  xml += R"(  <Node name="Needle">
    <EulerImplicitSolver rayleighMass="1"/>
    <SparseLDLSolver/>
    <URDFNeedleGuide name="guide" filename=")" +
         urdf + R"(" standoff="0.005" jointNames="entry_x entry_y entry_z azimuth tilt"
                     jointValues="0 0 0 0 0"/>
    <MechanicalObject name="frames" template="Rigid3d" position="@guide.position"/>
    <MeshTopology name="lines" lines="@guide.edges"/>
    <UniformMass totalMass="0.001389"/>
    <FixedConstraint indices="0"/>
    <BeamFEMForceField radius="@guide.radius" youngModulus="7.5e10" poissonRatio="0.3"/>
    <NeedleInsertionController name="controller" speed="0.04" maxDepth="0.05"/>
    <LinearSolverConstraintCorrection/>
  </Node>
  <PlanningProblem name="problem" skin="@Skin/surface" target="@Tumour/surface" )" +
         std::string(plate ? "bones=\"@Bone/surface\" " : "") +
         R"(guide="@Needle/guide" controller="@Needle/controller"/>
</Node>
)";
  return xml;
}

std::string write(const std::string& name, const std::string& text) {
  const std::string path = testing::scratchDir("plan_command_" + name) + "/" + name + ".scn";
  std::ofstream(path) << text;
  return path;
}

std::string plan(const std::string& arguments) {
  return testing::haystackBinary() + " plan " + arguments + " 2>&1";
}

TEST(PlanCommandTest, ASceneWithoutAPlanningProblemIsRefused) {
  const auto r = testing::runCommand(
      plan(std::string(HAYSTACK_SCENES_DIR) + "/examples/hanging_chain.scn --method static"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("hanging_chain.scn: the scene has no PlanningProblem"), std::string::npos)
      << r.output;
}

TEST(PlanCommandTest, ATargetOutsideTheBodyIsRefused) {
  const std::string scene = write("outside", planningScene(0.03, false));
  const auto r = testing::runCommand(plan(scene + " --method static"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("outside.scn: the target's centre (0.0, 0.0, 30.0) mm lies outside "
                          "the body"),
            std::string::npos)
      << r.output;
}

TEST(PlanCommandTest, AnEmptyInsertionZoneSaysWhichConstraintEmptiedIt) {
  const std::string scene = write("blocked", planningScene(-0.05, true));
  const auto r = testing::runCommand(plan(scene + " --method static"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("blocked.scn: the insertion zone is empty"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("cross a bone (/Bone/surface)"), std::string::npos) << r.output;
}

TEST(PlanCommandTest, AnUnknownMethodAndABudgetOfZeroAreUsageErrors) {
  const std::string scene = write("usage", planningScene(-0.05, false));
  auto r = testing::runCommand(plan(scene + " --method simplex"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--method: simplex not in {static,hst,dh,ex}"), std::string::npos)
      << r.output;
  r = testing::runCommand(plan(scene + " --method ex --budget 0"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--budget must be at least 1"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace haystack
