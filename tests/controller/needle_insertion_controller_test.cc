// The insertion controller pushes the needle's base at its speed, stops at the maximal depth, or
// once the tip has gone through a target surface.

#include <gtest/gtest.h>

#include <sstream>

#include "components/controller/needle_insertion_controller.h"
#include "framework/base_mechanical_state.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

using components::InsertionStatus;
using components::NeedleInsertionController;

class NeedleInsertionControllerTest : public testing::DiagnosticsTest {
 protected:
  static constexpr double kLength = 0.08;  // m, 4 beams along x

  /// A free needle (no gravity), its base driven; `extra` goes into the root node.
  std::unique_ptr<Scene> needle(const std::string& controller, const std::string& extra = "") {
    std::ostringstream xml;
    xml << "<Node name=\"root\" dt=\"0.01\" gravity=\"0 0 0\"><Node name=\"needle\">"
        << "<EulerImplicitSolver rayleighMass=\"5\"/><SparseLDLSolver/>"
        << "<MechanicalObject name=\"frames\" template=\"Rigid3d\" position=\"";
    for (int i = 0; i <= 4; ++i) xml << kLength * i / 4 << " 0 0 0 0 0 1 ";
    xml << "\"/><MeshTopology lines=\"0 1 1 2 2 3 3 4\"/>"
        << "<UniformMass totalMass=\"0.001\" vertexMass=\"1 1 2e-7 0 0 0 6e-5 0 0 0 6e-5\"/>"
        << "<FixedConstraint indices=\"0\"/>"
        << "<BeamFEMForceField radius=\"0.000635\" youngModulus=\"7.5e10\" poissonRatio=\"0.3\"/>"
        << controller << "</Node>" << extra << "</Node>";
    return loadText(xml.str(), "needle.scn");
  }
  static NeedleInsertionController& controller(Scene& s) {
    return *s.root().get<NeedleInsertionController>(Search::kDown);
  }
  static const std::vector<Rigid3Types::Coord>& frames(Scene& s) {
    return dynamic_cast<Rigid3State*>(s.root().findComponent("/needle/frames"))->x();
  }
};

TEST_F(NeedleInsertionControllerTest, PushesAtItsSpeedAndStopsAtTheMaximalDepth) {
  auto scene = needle("<NeedleInsertionController speed=\"0.04\" maxDepth=\"0.02\"/>");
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
  std::ostringstream target;
  target << "<Node name=\"tumour\"><MechanicalObject name=\"surface\" position=\"";
  for (int c = 0; c < 8; ++c)
    target << (c & 4 ? b : a) << ' ' << (c & 2 ? 0.005 : -0.005) << ' ' << (c & 1 ? 0.005 : -0.005)
           << ' ';
  target << "\"/><MeshTopology triangles=\"0 1 3 0 3 2 4 6 7 4 7 5 0 4 5 0 5 1 2 3 7 2 7 6 "
            "0 2 6 0 6 4 1 5 7 1 7 3\"/></Node>";
  auto scene = needle(
      "<NeedleInsertionController speed=\"0.04\" maxDepth=\"0.05\" target=\"@/tumour/surface\"/>",
      target.str());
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

}  // namespace
}  // namespace haystack
