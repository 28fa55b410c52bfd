#pragma once

// Checks shared by the tests of the scenes tools/scene/insertion_scene.cc writes (the datasets,
// `haystack phantom`, `haystack scene build`): the planning problem's links, the needle placed by
// its URDF guide where the hand-written frames were, and the guide's file next to the scene.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "components/controller/needle_insertion_controller.h"
#include "components/controller/urdf_needle_guide.h"
#include "framework/base_mechanical_state.h"
#include "framework/scene.h"
#include "plugins/planning/planning_problem.h"
#include "tests/test_support.h"

namespace haystack::testing {

/// The shipped URDF every writer copies.
inline std::string needleGuideSource() {
  return readFile(std::string(HAYSTACK_SCENES_DIR) + "/needle/needle_guide.urdf");
}

inline std::vector<std::string> surfaceNames(const std::vector<planning::TriangleSurface>& list) {
  std::vector<std::string> names;
  for (const auto& s : list) names.push_back(s.name);
  return names;
}

/// The scene's PlanningProblem links the skin, the tumour, the obstacles by kind (the states'
/// paths, in order), the needle's guide and controller and the wall's free region; every
/// surface has triangles; the controller's obstacles are the bones then the organs.
inline void expectPlanningProblem(Scene& scene, const std::vector<std::string>& bones,
                                  const std::vector<std::string>& vessels,
                                  const std::vector<std::string>& organs) {
  auto* problem = scene.root().get<planning::PlanningProblem>();
  ASSERT_NE(problem, nullptr) << "no PlanningProblem at the root";
  EXPECT_EQ(problem->name(), "problem");
  const planning::PlanningGeometry g = problem->geometry();
  EXPECT_EQ(g.skin.name, "/Skin/surface");
  EXPECT_EQ(g.target.name, "/Liver/Tumour/surface");
  EXPECT_EQ(surfaceNames(g.bones), bones);
  EXPECT_EQ(surfaceNames(g.vessels), vessels);
  EXPECT_EQ(surfaceNames(g.organs), organs);
  for (const planning::TriangleSurface* s : {&g.skin, &g.target}) {
    EXPECT_GT(s->triangles.size(), 100u) << s->name;
    EXPECT_GT(s->points.size(), 50u) << s->name;
  }
  EXPECT_EQ(problem->guide().path(), "/Needle/guide");
  EXPECT_EQ(problem->controller().path(), "/Needle/controller");
  ASSERT_NE(problem->wallRegion(), nullptr);
  EXPECT_EQ(problem->wallRegion()->path(), "/AbdominalWall/nearEntry");
  std::vector<std::string> obstacles;
  for (auto* state : problem->controller().obstacles()) obstacles.push_back(state->path());
  std::vector<std::string> expected = bones;
  expected.insert(expected.end(), organs.begin(), organs.end());
  EXPECT_EQ(obstacles, expected);
}

/// The needle's frames are those the writer used to write by hand: 21 frames, base first, the
/// tip 5 mm before `entry`, 8.5 mm apart along `direction` (unit), each frame's x axis along
/// it (the roll about the axis is the guide's); the guide's joints hold the entry point.
inline void expectNeedleOnApproach(Scene& scene, const Vec3& entry, const Vec3& direction) {
  auto& guide = scene.component<components::URDFNeedleGuide>("/Needle/guide");
  auto& frames = scene.component<MechanicalState<Rigid3Types>>("/Needle/frames");
  const auto& x = frames.x();
  ASSERT_EQ(x.size(), 21u);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Vec3 expected = entry - (0.005 + 0.0085 * double(20 - i)) * direction;
    EXPECT_LT((x[i].center - expected).norm(), 1e-9) << "frame " << i;
    EXPECT_LT((x[i].orientation * Vec3::UnitX() - direction).norm(), 1e-9) << "frame " << i;
  }
  EXPECT_NEAR(guide.jointValue("entry_x"), entry.x(), 1e-9);
  EXPECT_NEAR(guide.jointValue("entry_y"), entry.y(), 1e-9);
  EXPECT_NEAR(guide.jointValue("entry_z"), entry.z(), 1e-9);
  EXPECT_EQ(guide.jointValue("depth"), 0);
}

}  // namespace haystack::testing
