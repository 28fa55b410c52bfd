// `haystack picture`: the picture of dataset DS1 shows its tumour where the tumour is, and
// scenes that cannot be loaded or pictures that cannot be written give clear errors.

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/test_support.h"
#include "tools/render/png_image.h"
#include "tools/render/scene_picture.h"

namespace haystack {
namespace {

using testing::runCommand;
using tools::render::Image;

const std::string kDs1 = std::string(HAYSTACK_SCENES_DIR) + "/datasets/DS1/";

testing::CommandResult picture(const std::string& args) {
  return runCommand(testing::haystackBinary() + " picture " + args);
}

/// The tumour's green, whatever the translucent liver and skin over it: green well above red
/// and blue (no other role is green).
bool tumourColoured(tools::render::Rgb p) { return p.g > p.r + 25 && p.g > p.b + 25; }

class PictureCommandTest : public testing::DiagnosticsTest {
 protected:
  std::string dir_ = testing::scratchDir("picture_command");
};

TEST_F(PictureCommandTest, Ds1ShowsItsTumourWhereItIs) {
  const std::string png = dir_ + "/DS1.png";
  const auto result = picture(kDs1 + "DS1.scn --out " + png + " --width 640 --height 320");
  ASSERT_EQ(result.exit_code, 0) << result.output;
  const Image image = tools::render::readPng(png);
  ASSERT_EQ(image.width(), 640);
  ASSERT_EQ(image.height(), 320);

  // Where the tumour's centre projects, with the cameras the command used.
  auto scene = loadScene(kDs1 + "DS1.scn", testing::testFactory());
  tools::render::RenderScene geometry = tools::render::sceneGeometry(scene->root());
  geometry.title = "DS1";
  const auto options = tools::render::scenePictureOptions(geometry, 640, 320);
  const auto cameras = tools::render::panelCameras(geometry, options);
  ASSERT_EQ(cameras.size(), 2u);
  const auto json = nlohmann::json::parse(testing::readFile(kDs1 + "dataset.json"));
  const auto& c = json["tumour"]["centre"];
  const Vec3 centre(c[0].get<double>(), c[1].get<double>(), c[2].get<double>());
  const double radius = json["tumour"]["diameter"].get<double>() / 2;

  for (int panel = 0; panel < 2; ++panel) {
    const Vec3 expected = cameras[panel].project(centre);
    const double radius_px = radius * cameras[panel].scale();
    // Search where the anatomy is drawn (the legend's swatch is tumour-coloured too).
    Eigen::AlignedBox2d drawn;
    for (int corner = 0; corner < 8; ++corner)
      drawn.extend(
          cameras[panel]
              .project(options.fit_box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(corner)))
              .head<2>());
    double sx = 0, sy = 0, farthest = 0;
    int n = 0;
    for (int y = int(drawn.min().y()); y < int(drawn.max().y()); ++y)
      for (int x = int(drawn.min().x()); x < int(drawn.max().x()); ++x) {
        if (!tumourColoured(image.pixel(x, y))) continue;
        sx += x + 0.5;
        sy += y + 0.5;
        ++n;
        farthest = std::max(farthest, std::hypot(x + 0.5 - expected.x(), y + 0.5 - expected.y()));
      }
    ASSERT_GT(n, 10) << "panel " << panel;
    EXPECT_NEAR(sx / n, expected.x(), 0.5 * radius_px + 1) << "panel " << panel;
    EXPECT_NEAR(sy / n, expected.y(), 0.5 * radius_px + 1) << "panel " << panel;
    EXPECT_LT(farthest, radius_px + 2) << "panel " << panel;
    std::cout << "panel " << panel << ": " << n << " tumour pixels, centroid (" << sx / n << ", "
              << sy / n << "), expected (" << expected.x() << ", " << expected.y() << "), farthest "
              << farthest << " px, radius " << radius_px << " px\n";
  }
}

TEST_F(PictureCommandTest, UnreadableSceneAndUnwritableOutputAreErrors) {
  const std::string bad = dir_ + "/bad.scn";
  std::ofstream(bad) << "<Node name=\"root\">\n  <MechanicalObject position=\"1 2\"\n";
  auto r = picture(bad + " --out " + dir_ + "/bad.png");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(bad), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("haystack picture: the scene could not be loaded"), std::string::npos)
      << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/bad.png"));

  const std::string unwritable = dir_ + "/no/such/folder/DS1.png";
  r = picture(kDs1 + "DS1.scn --out " + unwritable);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(
      r.output.find("haystack picture: error: cannot write the PNG file \"" + unwritable + "\""),
      std::string::npos)
      << r.output;

  r = picture(dir_ + "/missing.scn --out " + dir_ + "/m.png");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("missing.scn"), std::string::npos) << r.output;
  r = picture(kDs1 + "DS1.scn");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--out is required"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace haystack
