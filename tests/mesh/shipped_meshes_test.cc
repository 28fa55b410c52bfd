// The meshes shipped under scenes/meshes/ (made by `haystack mesh`, see its README.md): the sizes
// the paper's scene asks for, closed boundaries, quality, and the fixed regions of the scenes.

#include <gtest/gtest.h>

#include <regex>
#include <sstream>
#include <string>

#include "components/register_components.h"
#include "framework/scene_loader.h"
#include "tests/mesh/mesh_checks.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

using testing::topologyOf;

const std::string kMeshes = std::string(HAYSTACK_SCENES_DIR) + "/meshes";

class ShippedMeshesTest : public testing::DiagnosticsTest {
 protected:
  void check(const std::string& name, std::size_t target) {
    auto volume = load(testing::volumeScene(name + ".msh"), kMeshes + "/scene.scn");
    auto surface = load(testing::surfaceScene(name + "_surface.msh"), kMeshes + "/scene.scn");
    testing::expectGoodMesh(topologyOf(*volume), target, &topologyOf(*surface));
    positions_ = topologyOf(*volume).positions();
  }
  /// Points of the shipped mesh inside the boxes of the BoxROI named `roi` in `scene` (m).
  std::size_t pointsInBoxes(const std::string& scene, const std::string& roi) {
    const std::string text = testing::readFile(std::string(HAYSTACK_SCENES_DIR) + "/" + scene);
    std::smatch m;
    EXPECT_TRUE(std::regex_search(text, m, std::regex("name=\"" + roi + "\" box=\"([^\"]*)\"")));
    std::istringstream in(m[1].str());
    std::vector<double> b;
    for (double v; in >> v;) b.push_back(v);
    EXPECT_EQ(b.size() % 6, 0u);
    std::size_t n = 0;
    for (const Vec3& p : positions_) {
      bool inside = false;
      for (std::size_t k = 0; k + 5 < b.size(); k += 6)
        inside |= p.x() >= b[k] && p.y() >= b[k + 1] && p.z() >= b[k + 2] && p.x() <= b[k + 3] &&
                  p.y() <= b[k + 4] && p.z() <= b[k + 5];
      n += inside;
    }
    return n;
  }
  std::vector<Vec3> positions_;
};

TEST_F(ShippedMeshesTest, LiverHasAboutFifteenThousandTetrahedra) {
  check("liver", 15000);
  // The scene fixes the end of the right lobe: some nodes, not most.
  const std::size_t fixed = pointsInBoxes("liver/liver_corotational.scn", "roi");
  EXPECT_GT(fixed, 30u);
  EXPECT_LT(fixed, positions_.size() / 10);
}

TEST_F(ShippedMeshesTest, AbdominalWallHasAboutTwentyFiveThousandTetrahedra) {
  check("abdominal_wall", 25000);
  // The rim is fixed: the two ends and the two long edges.
  const std::size_t fixed = pointsInBoxes("wall/abdominal_wall_linear.scn", "rim");
  EXPECT_GT(fixed, positions_.size() / 5);
  EXPECT_LT(fixed, positions_.size() / 2);
}

/// Number of indices an ROI selected in a loaded scene.
std::size_t roiCount(Scene& scene, const std::string& path) {
  Component* roi = scene.root().findComponent(path);
  if (!roi) return 0;
  std::istringstream in(roi->findField("indices")->print());
  std::size_t n = 0;
  for (long long i; in >> i;) ++n;
  return n;
}

// The scenes load and initialise without a warning (init only: a step of the liver takes a
// second or more), and their ROIs select what the boxes hold.
TEST_F(ShippedMeshesTest, LiverSceneLoads) {
  auto scene = loadScene(std::string(HAYSTACK_SCENES_DIR) + "/liver/liver_corotational.scn",
                         testing::testFactory());
  check("liver", 15000);
  EXPECT_EQ(roiCount(*scene, "Liver/roi"), pointsInBoxes("liver/liver_corotational.scn", "roi"));
}

TEST_F(ShippedMeshesTest, AbdominalWallSceneLoads) {
  auto scene = loadScene(std::string(HAYSTACK_SCENES_DIR) + "/wall/abdominal_wall_linear.scn",
                         testing::testFactory());
  check("abdominal_wall", 25000);
  EXPECT_EQ(roiCount(*scene, "AbdominalWall/rim"),
            pointsInBoxes("wall/abdominal_wall_linear.scn", "rim"));
}

}  // namespace
}  // namespace haystack
