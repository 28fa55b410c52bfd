// `haystack plan` as a user meets it: its bad inputs (a scene without a planning problem, a
// target outside the body, an empty insertion zone, an unknown method, a budget of 0) get a
// clear error and a non-zero exit.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "tests/test_support.h"

namespace haystack {
namespace {

/// `v` to 6 decimals: the values the scene's text had when it was written with std::to_string.
double sixDecimals(double v) { return std::round(v * 1e6) / 1e6; }

/// A small planning scene: a flat skin (z = 0, 20 cm square), an octahedral target at depth
/// `target_z` (m, negative inside), optionally a bone plate covering the whole skin 1 cm under
/// it, and the needle on its guide; no tissue (the static phase is all these tests need).
SceneGraphBuilder planningScene(double target_z, bool plate) {
  const std::string urdf = std::string(HAYSTACK_SCENES_DIR) + "/needle/needle_guide.urdf";
  std::vector<Vec3> skin;
  std::vector<Index> skin_triangles;
  const Index n = 10;
  for (Index j = 0; j <= n; ++j)
    for (Index i = 0; i <= n; ++i) {
      skin.emplace_back(sixDecimals(-0.1 + 0.02 * i), sixDecimals(-0.1 + 0.02 * j), 0.0);
      if (i < n && j < n) {
        const Index a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
        skin_triangles.insert(skin_triangles.end(), {a, b, d, a, d, c});
      }
    }
  const double r = 0.01;
  auto at = [](double x, double y, double z) {
    return Vec3(sixDecimals(x), sixDecimals(y), sixDecimals(z));
  };
  const std::vector<Vec3> target = {at(r, 0, target_z),     at(-r, 0, target_z),
                                    at(0, r, target_z),     at(0, -r, target_z),
                                    at(0, 0, target_z + r), at(0, 0, target_z - r)};
  const std::vector<Index> target_triangles = {0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4,
                                               2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5};
  const std::vector<Vec3> bone = {Vec3(-0.2, -0.2, -0.01), Vec3(0.2, -0.2, -0.01),
                                  Vec3(0.2, 0.2, -0.01), Vec3(-0.2, 0.2, -0.01)};
  SceneGraphBuilder scene;
  scene.root().set("dt", 0.01).set("gravity", Vec3(0, 0, 0));
  scene.root().add("FreeMotionAnimationLoop");
  scene.root().add("GenericConstraintSolver");
  auto surface = [&](const std::string& name, const std::vector<Vec3>& points,
                     const std::vector<Index>& triangles) {
    SceneNodeBuilder& node = scene.root().child(name);
    node.add("MeshTopology", "topology").set("position", points).set("triangles", triangles);
    node.add("MechanicalObject", "surface").set("template", "Vec3d");
  };
  surface("Skin", skin, skin_triangles);
  surface("Tumour", target, target_triangles);
  if (plate) surface("Bone", bone, {0, 1, 2, 0, 2, 3});
  SceneNodeBuilder& needle = scene.root().child("Needle");
  needle.add("EulerImplicitSolver").set("rayleighMass", 1);
  needle.add("SparseLDLSolver");
  needle.add("URDFNeedleGuide", "guide")
      .set("filename", urdf)
      .set("standoff", 0.005)
      .set("jointNames", "entry_x entry_y entry_z azimuth tilt")
      .set("jointValues", std::vector<double>{0, 0, 0, 0, 0});
  needle.add("MechanicalObject", "frames")
      .set("template", "Rigid3d")
      .set("position", "@guide.position");
  needle.add("MeshTopology", "lines").set("lines", "@guide.edges");
  needle.add("UniformMass").set("totalMass", 0.001389);
  needle.add("FixedConstraint").set("indices", 0);
  needle.add("BeamFEMForceField")
      .set("radius", "@guide.radius")
      .set("youngModulus", 7.5e10)
      .set("poissonRatio", 0.3);
  needle.add("NeedleInsertionController", "controller").set("speed", 0.04).set("maxDepth", 0.05);
  needle.add("LinearSolverConstraintCorrection");
  SceneComponentBuilder& problem = scene.root().add("PlanningProblem", "problem");
  problem.set("skin", "@Skin/surface").set("target", "@Tumour/surface");
  if (plate) problem.set("bones", "@Bone/surface");
  problem.set("guide", "@Needle/guide").set("controller", "@Needle/controller");
  return scene;
}

std::string write(const std::string& name, const SceneGraphBuilder& scene) {
  const std::string path = testing::scratchDir("plan_command_" + name) + "/" + name + ".scn";
  std::ofstream(path) << scene.xml();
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
