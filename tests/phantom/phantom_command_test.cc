// `haystack phantom` at reduced element counts (one patient, fast): the files it writes (the
// datasets' pictures and the needle guide's URDF too), that the same seed gives the same bytes,
// the meshes' checks, that a dataset's scene loads with its planning problem and its needle on
// the approach and steps, and clear errors for bad arguments.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "components/controller/needle_insertion_controller.h"
#include "framework/scene_loader.h"
#include "tests/mesh/mesh_checks.h"
#include "tests/scene/insertion_scene_checks.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

namespace fs = std::filesystem;
using testing::runCommand;
using testing::topologyOf;

const std::vector<std::string> kPatientFiles = {
    "abdominal_wall.msh", "skin.msh",          "liver.msh",     "liver_surface.msh", "ribs.msh",
    "portal_vein.msh",    "hepatic_veins.msh", "vena_cava.msh", "patient.json"};

class PhantomCommandTest : public testing::DiagnosticsTest {
 protected:
  static testing::CommandResult phantom(const std::string& args) {
    return runCommand(testing::haystackBinary() + " phantom " + args);
  }
  static std::string small(const std::string& out) {
    return "--patients 1 --seed 3 --wall-elements 2000 --liver-elements 1500 --out " + out;
  }
  std::string dir_ = testing::scratchDir("phantom_command");
};

TEST_F(PhantomCommandTest, SameSeedGivesTheSameFilesAndTheMeshesAreGood) {
  const auto first = phantom(small(dir_ + "/a"));
  ASSERT_EQ(first.exit_code, 0) << first.output;
  EXPECT_NE(first.output.find("radius ratio min"), std::string::npos) << first.output;
  const auto second = phantom(small(dir_ + "/b"));
  ASSERT_EQ(second.exit_code, 0) << second.output;
  std::vector<std::string> files = {"needle_guide.urdf"};
  for (const auto& f : kPatientFiles) files.push_back("patient1/" + f);
  for (int k = 1; k <= 3; ++k)
    for (const std::string& f : std::vector<std::string>{"/tumour.msh", "/dataset.json",
                                                         "/DS" + std::to_string(k) + ".scn",
                                                         "/DS" + std::to_string(k) + ".png"})
      files.push_back("DS" + std::to_string(k) + f);
  for (const auto& f : files) {
    ASSERT_TRUE(fs::exists(dir_ + "/a/" + f)) << f;
    EXPECT_EQ(testing::readFile(dir_ + "/a/" + f), testing::readFile(dir_ + "/b/" + f)) << f;
  }
  EXPECT_FALSE(fs::exists(dir_ + "/a/DS4"));
  // The scenes' guide (../needle_guide.urdf) is the shipped URDF, byte for byte.
  EXPECT_EQ(testing::readFile(dir_ + "/a/needle_guide.urdf"), testing::needleGuideSource());

  const std::string p = dir_ + "/a/patient1/";
  auto wall = load(testing::volumeScene("abdominal_wall.msh"), p + "scene.scn");
  testing::expectGoodMesh(topologyOf(*wall), 2000, nullptr);
  auto liver = load(testing::volumeScene("liver.msh"), p + "scene.scn");
  auto liver_surface = load(testing::surfaceScene("liver_surface.msh"), p + "scene.scn");
  testing::expectGoodMesh(topologyOf(*liver), 1500, &topologyOf(*liver_surface));
  for (const std::string name : {"ribs", "portal_vein", "hepatic_veins", "vena_cava"}) {
    auto s = load(testing::surfaceScene(name + ".msh"), p + "scene.scn");
    const auto& t = topologyOf(*s);
    EXPECT_EQ(testing::openEdges(t.triangles()), 0u) << name;
    EXPECT_GT(testing::enclosedVolume(t.positions(), t.triangles()), 0) << name;
  }
  auto tumour = load(testing::surfaceScene("tumour.msh"), dir_ + "/a/DS1/scene.scn");
  const auto& t = topologyOf(*tumour);
  EXPECT_EQ(testing::openEdges(t.triangles()), 0u);
  // Table 1: DS1 is 180 mm³.
  EXPECT_NEAR(testing::enclosedVolume(t.positions(), t.triangles()), 180e-9, 18e-9);

  const auto json = nlohmann::json::parse(testing::readFile(dir_ + "/a/DS1/dataset.json"));
  EXPECT_EQ(json["dataset"], "DS1");
  EXPECT_NEAR(json["tumour"]["diameter"].get<double>(), 0.014, 0.0014);
  EXPECT_EQ(json["table1"]["close_to_skin"], true);
  EXPECT_EQ(json["meshes"]["liver"]["tetrahedra"], topologyOf(*liver).tetrahedra().size());
  // Anchored: some nodes fixed (the vessels' entries), more with the ligaments' springs.
  EXPECT_GE(json["meshes"]["liver"]["fixed_nodes"].get<int>(), 3);
  EXPECT_GT(json["meshes"]["liver"]["fixed_nodes"].get<int>() +
                json["meshes"]["liver"]["sprung_nodes"].get<int>(),
            10);
}

TEST_F(PhantomCommandTest, DatasetSceneLoadsAndSteps) {
  const auto result = phantom(small(dir_));
  ASSERT_EQ(result.exit_code, 0) << result.output;
  for (int k = 1; k <= 3; ++k) {
    SCOPED_TRACE("DS" + std::to_string(k));
    const std::string ds = dir_ + "/DS" + std::to_string(k) + "/";
    auto scene = loadScene(ds + "DS" + std::to_string(k) + ".scn", testing::testFactory());
    testing::expectPlanningProblem(
        *scene, {"/Ribs/surface"},
        {"/Liver/PortalVein/surface", "/Liver/HepaticVeins/surface", "/Liver/VenaCava/surface"},
        {});
    const auto j = nlohmann::json::parse(testing::readFile(ds + "dataset.json"));
    const auto& needle = j["needle"];
    testing::expectNeedleOnApproach(
        *scene,
        {needle["entry"][0].get<double>(), needle["entry"][1].get<double>(),
         needle["entry"][2].get<double>()},
        {needle["direction"][0].get<double>(), needle["direction"][1].get<double>(),
         needle["direction"][2].get<double>()});
    auto& controller = *scene->root().get<components::NeedleInsertionController>(Search::kDown);
    for (int step = 0; step < 3; ++step) scene->step();
    EXPECT_NEAR(controller.depth(), 3 * 0.01 * 0.04, 1e-9);
    EXPECT_EQ(controller.status(), components::InsertionStatus::kInserting);
  }
}

TEST_F(PhantomCommandTest, BadArgumentsGiveClearErrors) {
  struct Case {
    std::string args, message;
  };
  const std::vector<Case> cases = {
      {"--patients 5 --out " + dir_, "patients are numbered 1 to 4, got 5"},
      {"--patients 1,1 --out " + dir_, "a patient is listed twice"},
      {"--patients x --out " + dir_, "--patients"},
      {"--seed -3 --out " + dir_, "--seed must be in [0, 4294967295], got -3"},
      {"--wall-elements 10 --out " + dir_, "--wall-elements must be a count in [100, 5000000]"},
      {"--liver-elements 0 --out " + dir_, "--liver-elements must be a count"},
      {"--patients 1", "--out is required"},
  };
  for (const auto& c : cases) {
    const auto r = phantom(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << "\n" << r.output;
  }
  const auto r = phantom("--out " + dir_ + "/no/such/folder");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("no folder"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace haystack
