// The insertion scene's writer (tools/scene/insertion_scene.h): the guide's joint values from the
// direction (the URDF's v = (sin t cos a, sin t sin a, -cos t)), the embedded URDF, the XML's
// needle, skin and planning problem, and its checks.

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "tests/scene/insertion_scene_checks.h"
#include "tools/scene/insertion_scene.h"

namespace haystack::tools::scene {
namespace {

TEST(InsertionSceneTest, TheEmbeddedGuideIsTheShippedUrdfByteForByte) {
  EXPECT_EQ(std::string(needleGuideUrdf()), haystack::testing::needleGuideSource());
}

TEST(InsertionSceneTest, GuideSettingsInvertTheGuidesDirection) {
  const Vec3 entry{0.01, -0.02, 0.003};
  for (const auto& [a, t] : {std::pair{0.5, 0.3}, std::pair{-2.0, 1.2}, std::pair{3.0, 0.05},
                             std::pair{-1.5707963267948966, 0.124}}) {
    const Vec3 v{std::sin(t) * std::cos(a), std::sin(t) * std::sin(a), -std::cos(t)};
    const auto g = guideSettings(entry, v);
    EXPECT_STREQ(g[0].joint, "entry_x");
    EXPECT_STREQ(g[1].joint, "entry_y");
    EXPECT_STREQ(g[2].joint, "entry_z");
    EXPECT_STREQ(g[3].joint, "azimuth");
    EXPECT_STREQ(g[4].joint, "tilt");
    for (int k = 0; k < 3; ++k) EXPECT_EQ(g[k].value, entry[k]);
    EXPECT_NEAR(g[3].value, a, 1e-14) << a << " " << t;
    EXPECT_NEAR(g[4].value, t, 1e-14) << a << " " << t;
  }
  // Straight down: no heading (0, not -0, which would be written "-0").
  const auto down = guideSettings(entry, {-0.0, 0.0, -1.0});
  EXPECT_EQ(down[3].value, 0);
  EXPECT_FALSE(std::signbit(down[3].value));
  EXPECT_EQ(down[4].value, 0);
  // Sideways and upwards: the tilt goes past pi/2 (beyond the guide's limits, for it to say).
  EXPECT_NEAR(guideSettings(entry, {0, 1, 0})[4].value, M_PI / 2, 1e-15);
  EXPECT_NEAR(guideSettings(entry, {0, 0, 1})[4].value, M_PI, 1e-15);
}

InsertionScene minimalScene() {
  InsertionScene s;
  s.comment = "test";
  s.wall_mesh = "wall.msh";
  s.liver_mesh = "liver.msh";
  s.tumour_mesh = "tumour.msh";
  s.skin_mesh = "skin.msh";
  s.guide_file = kNeedleGuideFile;
  s.fixed_balls = {{{0, 0, -0.1}, 0.02}};
  s.fixed_comment = "fixed";
  s.mapped = {{"PortalVein", "pv.msh"}};
  s.bones = {{"Ribs", "ribs.msh"}, {"Spine", "spine.msh"}};
  s.entry = {0.01, 0.02, 0};
  s.direction = {0, 0, -1};
  s.max_depth = 0.08;
  return s;
}

TEST(InsertionSceneTest, TheNeedleIsPlacedByTheGuideAndThePlanningProblemLinksTheSurfaces) {
  InsertionScene s = minimalScene();
  const std::string xml = insertionSceneXml(s);
  EXPECT_NE(xml.find("<URDFNeedleGuide name=\"guide\" filename=\"needle_guide.urdf\" "
                     "standoff=\"0.005\""),
            std::string::npos)
      << xml;
  EXPECT_NE(xml.find("jointNames=\"entry_x entry_y entry_z azimuth tilt\""), std::string::npos);
  EXPECT_NE(xml.find("jointValues=\"0.01 0.02 0 0 0\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("position=\"@guide.position\""), std::string::npos);
  EXPECT_NE(xml.find("lines=\"@guide.edges\""), std::string::npos);
  EXPECT_NE(xml.find("radius=\"@guide.radius\""), std::string::npos);
  EXPECT_EQ(xml.find("direction="), std::string::npos) << "the controller takes the frames' axis";
  // The guide comes before the frames that copy its positions.
  EXPECT_LT(xml.find("<URDFNeedleGuide"), xml.find("position=\"@guide.position\""));
  EXPECT_NE(xml.find("obstacles=\"@../Ribs/surface @../Spine/surface\""), std::string::npos);
  EXPECT_NE(xml.find("<Node name=\"Skin\">\n"
                     "    <MeshGmshLoader name=\"loader\" filename=\"skin.msh\"/>"),
            std::string::npos)
      << xml;
  EXPECT_NE(
      xml.find("<PlanningProblem name=\"problem\" skin=\"@Skin/surface\" "
               "target=\"@Liver/Tumour/surface\"\n"
               "                   bones=\"@Ribs/surface @Spine/surface\" "
               "vessels=\"@Liver/PortalVein/surface\"\n"
               "                   guide=\"@Needle/guide\" controller=\"@Needle/controller\"\n"
               "                   wallRegion=\"@AbdominalWall/nearEntry\"/>"),
      std::string::npos)
      << xml;
  EXPECT_EQ(xml.find("organs="), std::string::npos) << "none given";

  s.organs = {{"Stomach", "stomach.msh"}};
  const std::string with_organ = insertionSceneXml(s);
  EXPECT_NE(with_organ.find("organs=\"@Stomach/surface\""), std::string::npos);
  EXPECT_NE(with_organ.find("obstacles=\"@../Ribs/surface @../Spine/surface @../Stomach/surface\""),
            std::string::npos);
}

TEST(InsertionSceneTest, BallsWithAStiffnessAreHeldBySpringsTheOthersAreFixed) {
  InsertionScene s = minimalScene();
  s.fixed_balls = {{{0, 0, -0.1}, 0.015}, {{0.1, 0, -0.1}, 0.02, 20}, {{-0.1, 0, -0.1}, 0.02, 20}};
  const std::string xml = insertionSceneXml(s);
  EXPECT_NE(xml.find("<SphereROI name=\"roi\" centers=\"0 0 -0.1\" radii=\"0.015\"/>\n"
                     "    <FixedConstraint name=\"fixed\" indices=\"@roi.indices\"/>"),
            std::string::npos)
      << xml;
  EXPECT_NE(xml.find("<SphereROI name=\"ligaments\" centers=\"0.1 0 -0.1  -0.1 0 -0.1\" "
                     "radii=\"0.02 0.02\"/>\n"
                     "    <RestShapeSpringsForceField name=\"ligamentSprings\" "
                     "points=\"@ligaments.indices\" stiffness=\"20\"/>"),
            std::string::npos)
      << xml;
  // Only springs: no FixedConstraint in the liver.
  s.fixed_balls = {{{0.1, 0, -0.1}, 0.02, 20}};
  const std::string sprung = insertionSceneXml(s);
  EXPECT_EQ(sprung.find("indices=\"@roi.indices\""), std::string::npos);
  // Springs of different stiffnesses, or a negative one, are refused.
  s.fixed_balls = {{{0.1, 0, -0.1}, 0.02, 20}, {{-0.1, 0, -0.1}, 0.02, 30}};
  EXPECT_THROW(insertionSceneXml(s), std::invalid_argument);
  s.fixed_balls = {{{0.1, 0, -0.1}, 0.02, -1}};
  EXPECT_THROW(insertionSceneXml(s), std::invalid_argument);
}

TEST(InsertionSceneTest, InconsistentScenesAreRejected) {
  EXPECT_NO_THROW(insertionSceneXml(minimalScene()));
  InsertionScene no_skin = minimalScene();
  no_skin.skin_mesh.clear();
  EXPECT_THROW(insertionSceneXml(no_skin), std::invalid_argument);
  InsertionScene no_guide = minimalScene();
  no_guide.guide_file.clear();
  EXPECT_THROW(insertionSceneXml(no_guide), std::invalid_argument);
  InsertionScene not_unit = minimalScene();
  not_unit.direction = {0, 0, -2};
  EXPECT_THROW(insertionSceneXml(not_unit), std::invalid_argument);
}

}  // namespace
}  // namespace haystack::tools::scene
