// The plan's exports: the 3D Slicer line in the patient's LPS frame, the VTK files, the JSON of
// an evaluation.

#include "plugins/planning/plan_report.h"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/test_support.h"

namespace haystack::planning {
namespace {

Mat3 axes(std::initializer_list<Vec3> columns) {
  Mat3 m;
  int i = 0;
  for (const Vec3& c : columns) m.col(i++) = c;
  return m;
}

TEST(PlanningReport, SlicerLineIsInLpsMillimetres) {
  const std::string dir = testing::scratchDir("slicer_line");
  // The datasets' frame, "L S A": scene x is the patient's left (+L), y the head (+S), z the
  // front (-P).
  const Mat3 to_lps = axes({Vec3(1, 0, 0), Vec3(0, 0, 1), Vec3(0, -1, 0)});
  writeSlicerLine(dir + "/line.mrk.json", "plan", Vec3(0.01, 0.02, 0.03), Vec3(-0.01, 0, -0.05),
                  to_lps);
  const auto j = nlohmann::json::parse(testing::readFile(dir + "/line.mrk.json"));
  const auto& line = j.at("markups").at(0);
  EXPECT_EQ(line.at("type"), "Line");
  EXPECT_EQ(line.at("coordinateSystem"), "LPS");
  EXPECT_EQ(line.at("coordinateUnits"), "mm");
  const auto& points = line.at("controlPoints");
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[0].at("label"), "entry");
  const std::vector<double> entry = points[0].at("position");
  const std::vector<double> target = points[1].at("position");
  EXPECT_NEAR(entry[0], 10, 1e-12);   // left
  EXPECT_NEAR(entry[1], -30, 1e-12);  // 3 cm to the front: posterior -30 mm
  EXPECT_NEAR(entry[2], 20, 1e-12);   // superior
  EXPECT_NEAR(target[0], -10, 1e-12);
  EXPECT_NEAR(target[1], 50, 1e-12);
  EXPECT_NEAR(target[2], 0, 1e-12);
  EXPECT_NEAR(line.at("measurements").at(0).at("value").get<double>(),
              1e3 * (Vec3(0.01, 0.02, 0.03) - Vec3(-0.01, 0, -0.05)).norm(), 1e-9);
}

TEST(PlanningReport, VtkPolyDataHoldsThePointsTrianglesAndLines) {
  const std::string path = testing::scratchDir("vtk_polydata") + "/a.vtk";
  writeVtkPolyData(path, {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)}, {{0, 1, 2}},
                   {{0, 3}, {1, 2, 3}}, "test");
  std::istringstream in(testing::readFile(path));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "# vtk DataFile Version 3.0");
  const std::string text = testing::readFile(path);
  EXPECT_NE(text.find("DATASET POLYDATA\nPOINTS 4 double\n"), std::string::npos);
  EXPECT_NE(text.find("POLYGONS 1 4\n3 0 1 2\n"), std::string::npos);
  EXPECT_NE(text.find("LINES 2 7\n2 0 3\n3 1 2 3\n"), std::string::npos);
  EXPECT_THROW(writeVtkPolyData("/nonexistent/dir/a.vtk", {}, {}, {}, "x"), std::runtime_error);
}

TEST(PlanningReport, AnEvaluationsJsonHasItsSettingsOutcomeAndCosts) {
  Evaluation e;
  e.settings.entry = Vec3(0.01, 0, 0);
  e.settings.direction = directionFromAngles({M_PI / 2, 0.3});
  e.settings.depth = 0.05;
  e.outcome = Outcome::kMissedTarget;
  e.reason = "missed";
  e.terms = {0.1, 0.2, 0.3, 0.4, 1};
  e.target_centre_before = Vec3(0, 0, -0.05);
  e.target_centre_after = Vec3(0.003, 0, -0.054);
  e.index = 3;
  e.phase = "tracking";
  const nlohmann::json j = evaluationJson(e);
  EXPECT_EQ(j.at("simulation"), 3);
  EXPECT_EQ(j.at("phase"), "tracking");
  EXPECT_EQ(j.at("outcome"), "missed target");
  EXPECT_NEAR(j.at("settings").at("azimuth_deg").get<double>(), 90, 1e-9);
  EXPECT_NEAR(j.at("settings").at("tilt_deg").get<double>(), 0.3 * 180 / M_PI, 1e-9);
  EXPECT_NEAR(j.at("settings").at("entry_mm").at(0).get<double>(), 10, 1e-12);
  EXPECT_EQ(j.at("cost").at("f4_depth"), 0.4);
  EXPECT_EQ(j.at("cost").at("f"), 1);
  EXPECT_NEAR(j.at("target_motion_mm").get<double>(), 5, 1e-9);
  EXPECT_TRUE(j.at("distance_to_centre_mm").is_null()) << "not finite: null";
}

}  // namespace
}  // namespace haystack::planning
