// The datasets shipped under scenes/datasets/ (`haystack phantom --seed 1`, see its README.md):
// Table 1's tumours and situations as dataset.json records them, the mesh sizes and quality of
// every patient, the scenes' planning problems and needles (placed by the shared copy of the
// URDF guide where the hand-written frames were), and DS1's scene loading and stepping.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "components/controller/needle_insertion_controller.h"
#include "framework/scene_loader.h"
#include "plugins/planning/planning_problem.h"
#include "tests/mesh/mesh_checks.h"
#include "tests/scene/insertion_scene_checks.h"
#include "tests/test_support.h"
#include "tools/phantom/anatomy.h"

namespace haystack {
namespace {

namespace phantom = tools::phantom;
const std::string kDatasets = std::string(HAYSTACK_SCENES_DIR) + "/datasets";

class ShippedDatasetsTest : public testing::DiagnosticsTest {};

TEST_F(ShippedDatasetsTest, TumoursHaveTableOneSizesAndSituations) {
  for (int k = 1; k <= 12; ++k) {
    SCOPED_TRACE("DS" + std::to_string(k));
    const auto j = nlohmann::json::parse(
        testing::readFile(kDatasets + "/DS" + std::to_string(k) + "/dataset.json"));
    const phantom::TumourSpec& spec = phantom::tableOne(k);
    const auto& t = j["tumour"];
    EXPECT_NEAR(t["diameter"].get<double>(), spec.diameter, 0.10 * spec.diameter);
    EXPECT_NEAR(t["volume"].get<double>(), spec.volume, 0.10 * spec.volume);
    const double vessel = t["vessel_distance"], skin = t["skin_distance"];
    EXPECT_GT(vessel, 0);
    if (spec.close_to_vessels)
      EXPECT_LE(vessel, 0.005);
    else
      EXPECT_GT(vessel, 0.010);
    if (spec.close_to_skin)
      EXPECT_LE(skin, phantom::kCloseToSkin);
    else
      EXPECT_GT(skin, phantom::kFarFromSkin);
    EXPECT_EQ(j["patient"], (k - 1) / 3 + 1);
  }
}

TEST_F(ShippedDatasetsTest, PatientMeshesHaveThePapersSizesAndQuality) {
  for (int p = 1; p <= 4; ++p) {
    SCOPED_TRACE("patient " + std::to_string(p));
    const std::string dir = kDatasets + "/patient" + std::to_string(p) + "/";
    auto wall = load(testing::volumeScene("abdominal_wall.msh"), dir + "scene.scn");
    testing::expectGoodMesh(testing::topologyOf(*wall), 25000, nullptr);
    auto liver = load(testing::volumeScene("liver.msh"), dir + "scene.scn");
    auto surface = load(testing::surfaceScene("liver_surface.msh"), dir + "scene.scn");
    // The warped livers' worst element: radius ratio 0.19 (patient 1), so the bound is 0.15.
    testing::expectGoodMesh(testing::topologyOf(*liver), 15000, &testing::topologyOf(*surface),
                            0.15);
    const auto j = nlohmann::json::parse(testing::readFile(dir + "patient.json"));
    const std::size_t fixed = j["meshes"]["liver"]["fixed_nodes"];
    // Small anchors (the paper's vessel entries and ligaments), not a large part of the organ.
    EXPECT_GT(fixed, 30u);
    EXPECT_LT(fixed, testing::topologyOf(*liver).positions().size() / 15);
  }
}

Vec3 jvec(const nlohmann::json& j) {
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

TEST_F(ShippedDatasetsTest, TheGuideSharedByTheScenesIsTheShippedUrdf) {
  EXPECT_EQ(testing::readFile(kDatasets + "/needle_guide.urdf"), testing::needleGuideSource());
  for (int k = 1; k <= 12; ++k) {
    const std::string scn = testing::readFile(kDatasets + "/DS" + std::to_string(k) + "/DS" +
                                              std::to_string(k) + ".scn");
    EXPECT_NE(scn.find("filename=\"../needle_guide.urdf\""), std::string::npos) << k;
  }
}

TEST_F(ShippedDatasetsTest, ScenesDescribeTheirPlanningProblemAndPlaceTheNeedleOnTheApproach) {
  for (int k = 1; k <= 12; ++k) {
    SCOPED_TRACE("DS" + std::to_string(k));
    const std::string dir = kDatasets + "/DS" + std::to_string(k) + "/";
    auto scene = loadScene(dir + "DS" + std::to_string(k) + ".scn", testing::testFactory());
    testing::expectPlanningProblem(
        *scene, {"/Ribs/surface"},
        {"/Liver/PortalVein/surface", "/Liver/HepaticVeins/surface", "/Liver/VenaCava/surface"},
        {});
    // The phantom's frame in the patient: x to the left, y to the head, z out of the front; a
    // point at the front (+z) is anterior, -P in LPS.
    const auto* planning_problem = scene->root().get<planning::PlanningProblem>();
    EXPECT_EQ(planning_problem->patientAxes(), "L S A");
    EXPECT_EQ(planning_problem->sceneToLps() * Vec3(0, 0, 1), Vec3(0, -1, 0));
    EXPECT_EQ(planning_problem->sceneToLps() * Vec3(0, 1, 0), Vec3(0, 0, 1));
    const auto j = nlohmann::json::parse(testing::readFile(dir + "dataset.json"));
    testing::expectNeedleOnApproach(*scene, jvec(j["needle"]["entry"]),
                                    jvec(j["needle"]["direction"]));
    // The skin is the patient's (skin.msh: the wall's outer surface, every triangle on it).
    const std::string patient = kDatasets + "/patient" + std::to_string((k - 1) / 3 + 1) + "/";
    auto skin = load(testing::surfaceScene("skin.msh"), patient + "scene.scn");
    const auto& problem = *scene->root().get<planning::PlanningProblem>();
    EXPECT_EQ(problem.geometry().skin.triangles, testing::topologyOf(*skin).triangles());
  }
}

TEST_F(ShippedDatasetsTest, DS1SceneLoadsAndStepsAlongTheNeedlesAxis) {
  auto scene = loadScene(kDatasets + "/DS1/DS1.scn", testing::testFactory());
  auto& controller = *scene->root().get<components::NeedleInsertionController>(Search::kDown);
  auto& frames = scene->component<MechanicalState<Rigid3Types>>("/Needle/frames");
  const Vec3 start = frames.x()[0].center;
  const Vec3 axis = (frames.x()[1].center - start).normalized();
  for (int step = 0; step < 3; ++step) scene->step();
  EXPECT_NEAR(controller.depth(), 3 * 0.01 * 0.04, 1e-9);
  EXPECT_EQ(controller.status(), components::InsertionStatus::kInserting);
  // The controller took its start and axis from the frames the guide placed.
  EXPECT_LT((frames.x()[0].center - (start + controller.depth() * axis)).norm(), 1e-12);
}

}  // namespace
}  // namespace haystack
