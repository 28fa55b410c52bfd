// The bundled example, a SOFA-style hanging chain, run through `haystack run`: it must exit 0
// and end hanging straight down with each spring stretched by the weight below it.

#include <gtest/gtest.h>

#include <sstream>

#include "tests/test_support.h"

namespace haystack {
namespace {

/// The numbers after "  X= " in a --print-state file.
std::vector<double> finalPositions(const std::string& text) {
  std::vector<double> out;
  const std::size_t at = text.find("  X= ");
  if (at == std::string::npos) return out;
  std::istringstream line(text.substr(at + 5, text.find('\n', at) - at - 5));
  double v;
  while (line >> v) out.push_back(v);
  return out;
}

TEST(HangingChainTest, SettlesWherePhysicsSays) {
  const std::string dir = testing::scratchDir("hanging_chain");
  const std::string state = dir + "/state.txt";
  const auto result = testing::runCommand(testing::haystackBinary() + " run " +
                                          HAYSTACK_SCENES_DIR "/examples/hanging_chain.scn" +
                                          " --steps 1000 --print-state " + state);
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("1000 steps of 0.01 s"), std::string::npos) << result.output;
  EXPECT_NE(result.output.find("per step"), std::string::npos) << "a timing summary";

  const auto x = finalPositions(testing::readFile(state));
  constexpr int kNodes = 11;
  ASSERT_EQ(x.size(), 3u * kNodes);
  constexpr double kMass = 0.1, kGravity = 9.81, kStiffness = 500, kRest = 0.1;
  double y = 0;
  for (int j = 1; j < kNodes; ++j) {
    // Spring j (node j-1 to node j) carries the nodes j..10.
    y -= kRest + (kNodes - j) * kMass * kGravity / kStiffness;
    EXPECT_NEAR(x[3 * j + 0], 0.0, 1e-5) << "node " << j << " hangs straight below the anchor";
    EXPECT_NEAR(x[3 * j + 1], y, 1e-5) << "node " << j;
    EXPECT_NEAR(x[3 * j + 2], 0.0, 1e-12) << "no motion out of the plane";
  }
  EXPECT_EQ(x[0], 0.0);
  EXPECT_EQ(x[1], 0.0);
}

TEST(HangingChainTest, ExportsVtkFilesEveryKSteps) {
  const std::string dir = testing::scratchDir("hanging_chain_vtk");
  const auto result = testing::runCommand(
      testing::haystackBinary() + " run " HAYSTACK_SCENES_DIR "/examples/hanging_chain.scn" +
      " --steps 20 --export-vtk " + dir + " --every 5 --quiet");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  for (const char* name : {"Chain_dofs_0.vtk", "Chain_dofs_1.vtk", "Chain_dofs_4.vtk"}) {
    const std::string text = testing::readFile(dir + "/" + name);
    EXPECT_NE(text.find("DATASET UNSTRUCTURED_GRID"), std::string::npos) << name;
    EXPECT_NE(text.find("POINTS 11 double"), std::string::npos) << name;
    EXPECT_NE(text.find("CELLS 10 30"), std::string::npos) << name << ": the chain's 10 lines";
  }
  EXPECT_EQ(testing::readFile(dir + "/Chain_dofs_5.vtk"), "")
      << "20 steps / 5 = 4 files + the initial one";
}

TEST(HaystackCliTest, HelpExplainsEveryOption) {
  const auto top = testing::runCommand(testing::haystackBinary() + " --help");
  EXPECT_EQ(top.exit_code, 0);
  EXPECT_NE(top.output.find("run"), std::string::npos);
  const auto run = testing::runCommand(testing::haystackBinary() + " run --help");
  EXPECT_EQ(run.exit_code, 0);
  for (const char* option : {"--steps", "--dt", "--export-vtk", "--every", "--print-state"})
    EXPECT_NE(run.output.find(option), std::string::npos) << option;
}

TEST(HaystackCliTest, BadUsageExitsNonZero) {
  EXPECT_NE(testing::runCommand(testing::haystackBinary()).exit_code, 0);
  EXPECT_NE(testing::runCommand(testing::haystackBinary() + " run /nonexistent.scn").exit_code, 0);
  EXPECT_NE(testing::runCommand(testing::haystackBinary() + " run " HAYSTACK_SCENES_DIR
                                                            "/examples/hanging_chain.scn --dt -1")
                .exit_code,
            0);
}

TEST(HaystackCliTest, DtOptionReplacesTheScenesTimeStep) {
  const auto result = testing::runCommand(testing::haystackBinary() +
                                          " run " HAYSTACK_SCENES_DIR
                                          "/examples/hanging_chain.scn --steps 10 --dt 0.002");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("10 steps of 0.002 s, simulated time 0.02 s"), std::string::npos)
      << result.output;
}

TEST(HaystackCliTest, DescribeListsAttributesWithUnits) {
  const auto result = testing::runCommand(testing::haystackBinary() + " describe UniformMass");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_NE(result.output.find("totalMass"), std::string::npos);
  EXPECT_NE(result.output.find("kg"), std::string::npos);
  const auto unknown = testing::runCommand(testing::haystackBinary() + " describe UniformMas");
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_NE(unknown.output.find("did you mean \"UniformMass\""), std::string::npos);
}

}  // namespace
}  // namespace haystack
