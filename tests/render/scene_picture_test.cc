// Scene pictures: the role of an object from its node's name, and the geometry taken from a
// scene graph (tetrahedra as their boundary, triangles, a needle's frames as a line and its
// insertion path).

#include <gtest/gtest.h>

#include "tests/test_support.h"
#include "tools/render/scene_picture.h"

namespace haystack::tools::render {
namespace {

TEST(ScenePictureTest, RolesComeFromNodeNames) {
  struct Case {
    std::string name;
    Role role;
  };
  for (const auto& c : std::vector<Case>{{"AbdominalWall", Role::kSkin},
                                         {"skin", Role::kSkin},
                                         {"Liver", Role::kLiver},
                                         {"LiverTumour", Role::kTumour},
                                         {"Tumor2", Role::kTumour},
                                         {"PortalVein", Role::kVessel},
                                         {"HepaticVeins", Role::kVessel},
                                         {"VenaCava", Role::kVessel},
                                         {"Aorta", Role::kVessel},
                                         {"Ribs", Role::kBone},
                                         {"Needle", Role::kNeedle},
                                         {"Block", Role::kOther}})
    EXPECT_EQ(roleStyle(c.name).role, c.role) << c.name;
  EXPECT_LT(roleStyle("AbdominalWall").opacity, 1);
  EXPECT_LT(roleStyle("Liver").opacity, 1);
  EXPECT_EQ(roleStyle("LiverTumour").opacity, 1);
  EXPECT_NE(roleStyle("LiverTumour").colour, roleStyle("Liver").colour);
}

class SceneGeometryTest : public haystack::testing::DiagnosticsTest {};

TEST_F(SceneGeometryTest, TakesEachObjectsGeometry) {
  auto scene = loadText(R"(
    <Node name="root" gravity="0 0 0">
      <Node name="AbdominalWall">
        <MeshTopology position="0 0 0 1 0 0 0 1 0 0 0 1 1 1 1" tetrahedra="0 1 2 3 1 2 3 4"/>
        <MechanicalObject name="dofs" position="0 0 0 1 0 0 0 1 0 0 0 1 1 1 1"/>
      </Node>
      <Node name="LiverTumour">
        <MeshTopology position="0 0 0 1 0 0 0 1 0 1 1 0" triangles="0 1 2" quads="0 1 3 2"/>
      </Node>
      <Node name="Needle">
        <MechanicalObject name="frames" template="Rigid3d"
                          position="0 0 2 0 0 0 1  0 0 1.5 0 0 0 1  0 0 1 0 0 0 1"/>
        <MeshTopology lines="0 1 1 2"/>
        <NeedleInsertionController needle="@frames" direction="0 0 -2" maxDepth="0.25"/>
      </Node>
    </Node>)");
  const RenderScene geometry = sceneGeometry(scene->root());
  ASSERT_EQ(geometry.meshes.size(), 2u);
  EXPECT_EQ(geometry.meshes[0].label, "Abdominal wall");
  EXPECT_EQ(geometry.meshes[0].triangles.size(), 6u);  // 8 faces, the shared one inside
  EXPECT_LT(geometry.meshes[0].opacity, 1);
  EXPECT_EQ(geometry.meshes[1].label, "Liver tumour");
  EXPECT_EQ(geometry.meshes[1].triangles.size(), 3u);  // a triangle and a quad in two
  EXPECT_EQ(geometry.meshes[1].colour, roleStyle("Tumour").colour);
  ASSERT_EQ(geometry.polylines.size(), 2u);
  EXPECT_EQ(geometry.polylines[0].label, "Needle");
  ASSERT_EQ(geometry.polylines[0].points.size(), 3u);
  EXPECT_EQ(geometry.polylines[0].points[2], Vec3(0, 0, 1));
  // The path: the tip pushed maxDepth along the direction.
  EXPECT_EQ(geometry.polylines[1].label, "Needle path");
  ASSERT_EQ(geometry.polylines[1].points.size(), 2u);
  EXPECT_TRUE(geometry.polylines[1].points[1].isApprox(Vec3(0, 0, 0.75)));
  EXPECT_GT(geometry.polylines[1].dash, 0);
}

TEST_F(SceneGeometryTest, ASkinOverAWallIsTheWallsFaceAndNotDrawnTwice) {
  const testing::NodeContent wall = [](SceneNodeBuilder& root) {
    root.child("AbdominalWall")
        .add("MeshTopology")
        .set("position", std::vector<double>{0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1})
        .set("tetrahedra", std::vector<Index>{0, 1, 2, 3});
  };
  const testing::NodeContent skin = [](SceneNodeBuilder& root) {
    root.child("Skin")
        .add("MeshTopology")
        .set("position", std::vector<double>{0, 0, 0, 1, 0, 0, 0, 1, 0})
        .set("triangles", std::vector<Index>{0, 1, 2});
  };
  SceneGraphBuilder wall_and_skin;
  wall(wall_and_skin.root());
  skin(wall_and_skin.root());
  auto both = load(wall_and_skin);
  const RenderScene geometry = sceneGeometry(both->root());
  ASSERT_EQ(geometry.meshes.size(), 1u);
  EXPECT_EQ(geometry.meshes[0].label, "Abdominal wall");
  SceneGraphBuilder skin_alone;
  skin(skin_alone.root());
  auto alone = load(skin_alone);
  ASSERT_EQ(sceneGeometry(alone->root()).meshes.size(), 1u);
  EXPECT_EQ(sceneGeometry(alone->root()).meshes[0].label, "Skin");
}

TEST_F(SceneGeometryTest, WithoutADirectionThePathFollowsTheNeedlesAxis) {
  // The controller then pushes along the frames' axis (as in the scenes the guide places).
  auto scene = loadText(R"(
    <Node name="root" gravity="0 0 0">
      <Node name="Needle">
        <MechanicalObject name="frames" template="Rigid3d"
                          position="0 0 2 0 0 0 1  0 0.5 1.5 0 0 0 1  0 1 1 0 0 0 1"/>
        <MeshTopology lines="0 1 1 2"/>
        <NeedleInsertionController needle="@frames" maxDepth="0.5"/>
      </Node>
    </Node>)");
  const RenderScene geometry = sceneGeometry(scene->root());
  ASSERT_EQ(geometry.polylines.size(), 2u);
  EXPECT_EQ(geometry.polylines[1].label, "Needle path");
  ASSERT_EQ(geometry.polylines[1].points.size(), 2u);
  const Vec3 end = Vec3(0, 1, 1) + 0.5 * Vec3(0, 1, -1).normalized();
  EXPECT_TRUE(geometry.polylines[1].points[1].isApprox(end)) << geometry.polylines[1].points[1];
}

}  // namespace
}  // namespace haystack::tools::render
