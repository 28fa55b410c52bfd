// WriteState writes SOFA's text format at SOFA's times.

#include <gtest/gtest.h>

#include "tests/test_support.h"

namespace haystack {
namespace {

class WriteStateTest : public testing::DiagnosticsTest {};

TEST_F(WriteStateTest, WritesSofasFormatEveryPeriod) {
  const std::string dir = testing::scratchDir("write_state");
  const std::string file = dir + "/out.txt";
  {
    auto scene = loadText(R"(<Node name="root" dt="0.1" gravity="0 0 0">
  <EulerImplicitSolver/>
  <CGLinearSolver/>
  <MechanicalObject name="dofs" position="0 0 0  1 2 3" velocity="1 0 0  0 0 0"/>
  <UniformMass totalMass="1"/>
  <WriteState filename=")" +
                          file + R"(" writeV="1" period="0.2"/>
</Node>)");
    scene->step(5);
  }
  // Written at the start of steps at t = 0, 0.2, 0.4 (SOFA's AnimateBeginEvent).
  const std::string expected =
      "T= 0\n  X= 0 0 0 1 2 3\n  V= 1 0 0 0 0 0\n"
      "T= 0.2\n  X= 0.2 0 0 1 2 3\n  V= 1 0 0 0 0 0\n"
      "T= 0.4\n  X= 0.4 0 0 1 2 3\n  V= 1 0 0 0 0 0\n";
  EXPECT_EQ(testing::readFile(file), expected);
}

TEST_F(WriteStateTest, WritesAtListedTimesAndRestartsOnReset) {
  const std::string dir = testing::scratchDir("write_state_times");
  const std::string file = dir + "/out.txt";
  auto scene = loadText(R"(<Node name="root" dt="0.1" gravity="0 0 0">
  <EulerImplicitSolver/>
  <CGLinearSolver/>
  <MechanicalObject name="dofs" position="0 0 0" velocity="0 1 0"/>
  <UniformMass totalMass="1"/>
  <WriteState filename=")" +
                        file + R"(" time="0.3"/>
</Node>)");
  scene->step(6);
  EXPECT_EQ(testing::readFile(file), "T= 0.3\n  X= 0 0.3 0\n");
  scene->reset();
  scene->step(6);
  EXPECT_EQ(testing::readFile(file), "T= 0.3\n  X= 0 0.3 0\n")
      << "a reset run starts the file again";
}

}  // namespace
}  // namespace haystack
