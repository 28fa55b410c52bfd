// BoxROI, SphereROI and ComplementaryROI: which points are selected (boundaries included), several
// regions, the tetrahedra inside, a FixedConstraint linked to the indices, an edit of the box
// applied by Scene::reinit(), and the errors for bad regions.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "components/engine/box_roi.h"
#include "components/engine/complementary_roi.h"
#include "components/engine/sphere_roi.h"
#include "components/projectiveconstraint/fixed_constraint.h"
#include "tests/spring_scenes.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

using components::BoxROI;
using components::ComplementaryROI;
using components::FixedConstraint;
using components::SphereROI;

class RoiTest : public testing::DiagnosticsTest {
 protected:
  /// The errors of a scene that must fail, without the last line break.
  std::string errors(const std::string& xml) {
    std::string text = loadError(xml);
    if (!text.empty() && text.back() == '\n') text.pop_back();
    return text;
  }
};

template <class T>
T* find(Scene& scene, const std::string& path) {
  auto* c = dynamic_cast<T*>(scene.root().findComponent(path));
  EXPECT_NE(c, nullptr) << path;
  return c;
}

TEST_F(RoiTest, BoxSelectsPointsInsideWithItsBoundary) {
  // 0: a corner, 1: the opposite corner, 2: the centre, 3: outside in x, 4: just above zmax,
  // 5: on a face.
  auto scene = loadText(R"(<Node name="root">
  <BoxROI name="roi" box="0 0 0 1 1 1"
          position="0 0 0  1 1 1  0.5 0.5 0.5  2 0 0  1 1 1.000001  0.5 0 0.5"/>
</Node>)");
  auto* roi = find<BoxROI>(*scene, "roi");
  EXPECT_EQ(roi->indices(), (std::vector<Index>{0, 1, 2, 5}));
  EXPECT_EQ(roi->findField("pointsInROI")->print(), "0 0 0 1 1 1 0.5 0.5 0.5 0.5 0 0.5");
}

TEST_F(RoiTest, BoxCornersInEitherOrderAsSofaReadsThem) {
  // SOFA swaps a min above its max: "1 1 1 0 0 0" and "0 1 0 1 0 1" are the unit cube too.
  for (const char* box : {"0 0 0 1 1 1", "1 1 1 0 0 0", "0 1 0 1 0 1"}) {
    auto scene =
        loadText(std::string(R"(<Node name="root"><BoxROI name="roi" box=")") + box +
                 R"(" position="0 0 0  1 1 1  0.5 0.5 0.5  2 0 0  0.5 -0.1 0.5"/></Node>)");
    EXPECT_EQ(find<BoxROI>(*scene, "roi")->indices(), (std::vector<Index>{0, 1, 2})) << box;
  }
}

TEST_F(RoiTest, SeveralBoxesGiveEachPointOnceSorted) {
  // Point 1 is in both boxes; point 3 only in the second; point 0 in the first.
  auto scene = loadText(R"(<Node name="root">
  <BoxROI name="roi" box="-1 -1 -1 0.5 0.5 0.5   0 0 0 2 2 2"
          position="-0.5 0 0  0.2 0.2 0.2  5 5 5  1.5 1.5 1.5"/>
</Node>)");
  EXPECT_EQ(find<BoxROI>(*scene, "roi")->indices(), (std::vector<Index>{0, 1, 3}));
}

TEST_F(RoiTest, BoxSelectsTetrahedraWithAllPointsInside) {
  auto scene = loadText(R"(<Node name="root">
  <BoxROI name="roi" box="0 0 0 1 1 1" position="0 0 0  1 0 0  0 1 0  0 0 1  0 0 2"
          tetrahedra="0 1 2 3  1 2 3 4"/>
</Node>)");
  auto* roi = find<BoxROI>(*scene, "roi");
  EXPECT_EQ(roi->tetrahedronIndices(), (std::vector<Index>{0}));
  EXPECT_EQ(roi->findField("tetrahedraInROI")->print(), "0 1 2 3");
}

TEST_F(RoiTest, SphereSelectsPointsWithinTheRadius) {
  // Radius 1 around the origin (boundary point 1 included), radius 0.1 around (5, 0, 0).
  auto scene = loadText(R"(<Node name="root">
  <SphereROI name="two" centers="0 0 0  5 0 0" radii="1 0.1"
             position="0 0 0  0 1 0  0.8 0.8 0  5.05 0 0  4.5 0 0"/>
  <SphereROI name="shared" centers="0 0 0  5 0 0" radii="1"
             position="0 0 0  0 1 0  0.8 0.8 0  5.05 0 0  4.5 0 0"/>
</Node>)");
  EXPECT_EQ(find<SphereROI>(*scene, "two")->indices(), (std::vector<Index>{0, 1, 3}));
  EXPECT_EQ(find<SphereROI>(*scene, "shared")->indices(), (std::vector<Index>{0, 1, 3, 4}));
}

TEST_F(RoiTest, PointsDefaultToTheStateOfTheNode) {
  auto scene = loadText(R"(<Node name="root">
  <MechanicalObject name="dofs" position="0 0 0  1 0 0  2 0 0"/>
  <SphereROI name="roi" centers="2 0 0" radii="1.5"/>
</Node>)");
  EXPECT_EQ(find<SphereROI>(*scene, "roi")->indices(), (std::vector<Index>{1, 2}));
}

// The spring block of spring_scenes.h with its bottom face (y = 0) fixed through a BoxROI of
// `box` (xmin ymin zmin xmax ymax zmax, m).
SceneGraphBuilder blockFixedByRoi(const std::vector<double>& box) {
  return testing::springBlockScene(
      4, testing::kDirectSolver.add, 0.01, [&box](SceneNodeBuilder& block) {
        block.add("BoxROI", "roi").set("box", box);
        block.add("FixedConstraint", "fix").set("indices", "@roi.indices");
      });
}

TEST_F(RoiTest, FixedConstraintTakesTheIndicesAndTheFixedNodesDoNotMove) {
  auto scene = load(blockFixedByRoi({-1, -0.001, -1, 1, 0.001, 1}));
  auto* roi = find<BoxROI>(*scene, "/Block/roi");
  auto* fix = find<FixedConstraint<Vec3Types>>(*scene, "/Block/fix");
  auto* dofs = find<Vec3State>(*scene, "/Block/dofs");
  // The bottom face of the 4 x 4 x 4 block: nodes (i, 0, k), index (4 i) 4 + k.
  std::vector<Index> bottom;
  for (Index i = 0; i < 4; ++i)
    for (Index k = 0; k < 4; ++k) bottom.push_back(16 * i + k);
  EXPECT_EQ(roi->indices(), bottom);
  EXPECT_EQ(fix->indices(), bottom);

  const std::vector<Vec3> before = dofs->x();
  scene->step(20);
  double sag = 0;
  for (Index i = 0; i < dofs->size(); ++i) {
    const bool fixed = std::find(bottom.begin(), bottom.end(), i) != bottom.end();
    if (fixed)
      EXPECT_EQ(dofs->x()[i], before[i]) << "fixed node " << i;
    else
      sag = std::max(sag, before[i].y() - dofs->x()[i].y());
  }
  EXPECT_GT(sag, 1e-3) << "the free nodes sag under gravity";
}

TEST_F(RoiTest, EditingTheBoxThenReinitMovesTheFixedRegion) {
  auto scene = load(blockFixedByRoi({-1, -0.001, -1, 1, 0.001, 1}));
  auto* roi = find<BoxROI>(*scene, "/Block/roi");
  auto* fix = find<FixedConstraint<Vec3Types>>(*scene, "/Block/fix");
  auto* dofs = find<Vec3State>(*scene, "/Block/dofs");
  scene->step(5);

  // Hang the block by its top face instead (y = 0.3 ± 0.01).
  auto* box = dynamic_cast<Data<std::vector<Vec6>>*>(roi->findField("box"));
  ASSERT_NE(box, nullptr);
  Vec6 top;
  top << -1, 0.28, -1, 1, 0.32, 1;
  box->setValue({top});
  scene->reinit();
  std::vector<Index> top_face;
  for (Index i = 0; i < 4; ++i)
    for (Index k = 0; k < 4; ++k) top_face.push_back(16 * i + 12 + k);
  EXPECT_EQ(roi->indices(), top_face);
  EXPECT_EQ(fix->indices(), top_face);

  const std::vector<Vec3> before = dofs->x();
  scene->step(20);
  for (Index i : top_face) EXPECT_EQ(dofs->x()[i], before[i]) << "newly fixed node " << i;
  EXPECT_LT(dofs->x()[0].y(), before[0].y() - 1e-3) << "a bottom node, now free, falls";
}

TEST_F(RoiTest, BadRegionsAreErrors) {
  EXPECT_EQ(
      errors(R"(<Node name="root">
  <BoxROI name="roi" box="0 0 0 1 1 1  0 nan 0 1 1 1" position="0 0 0"/>
</Node>)"),
      "bad.scn:2: error: BoxROI 'roi': attribute 'box': expected a number, got \"nan\" (entry "
      "8)");
  EXPECT_EQ(errors(R"(<Node name="root">
  <BoxROI name="roi" box="0 0 0 1 1" position="0 0 0"/>
</Node>)"),
            "bad.scn:2: error: BoxROI 'roi': attribute 'box': expected a multiple of 6 numbers (6 "
            "per entry), got 5 numbers");
  EXPECT_EQ(errors(R"(<Node name="root">
  <SphereROI name="roi" centers="0 0 0" radii="0" position="0 0 0"/>
</Node>)"),
            "bad.scn:2: error: SphereROI 'roi': attribute 'radii': expected positive numbers, got "
            "\"0\"");
  EXPECT_EQ(errors(R"(<Node name="root">
  <SphereROI name="roi" centers="0 0 0  1 0 0  2 0 0" radii="1 2" position="0 0 0"/>
</Node>)"),
            "bad.scn:2: error: SphereROI 'roi': attribute 'radii': expected 3 radii (one per "
            "center) or one for all, got 2");
  EXPECT_EQ(
      errors(R"(<Node name="root">
  <BoxROI name="roi" box="0 0 0 1 1 1"/>
  <MechanicalObject name="dofs" position="0 0 0"/>
</Node>)"),
      "bad.scn:2: error: BoxROI 'roi': attribute 'position': no position given, and /dofs "
      "comes after this engine: put the engine after it, or link position=\"@dofs.position\"");
}

TEST_F(RoiTest, ComplementaryKeepsThePointsInNoSet) {
  // Six points on a line; the sphere takes 0..2 (within 2 of the origin, boundary included), a
  // second set takes 4; the complement is 3 and 5, and fixes them.
  auto scene = loadText(R"(<Node name="root">
  <MechanicalObject name="dofs" position="0 0 0  1 0 0  2 0 0  3 0 0  4 0 0  5 0 0"/>
  <SphereROI name="near" centers="0 0 0" radii="2"/>
  <ComplementaryROI name="far" position="@dofs.position" nbSet="2" setS1="@near.indices"
                    setS2="4"/>
  <FixedConstraint name="fixed" indices="@far.indices"/>
</Node>)");
  EXPECT_EQ(find<SphereROI>(*scene, "near")->indices(), (std::vector<Index>{0, 1, 2}));
  EXPECT_EQ(find<ComplementaryROI>(*scene, "far")->indices(), (std::vector<Index>{3, 5}));
  EXPECT_EQ(scene->root().findComponent("far")->findField("pointsInROI")->print(), "3 0 0 5 0 0");
  EXPECT_EQ(scene->root().findComponent("fixed")->findField("indices")->print(), "3 5");
  // No set: every point; the node's state when no position is given.
  auto all = loadText(R"(<Node name="root">
  <MechanicalObject name="dofs" position="0 0 0  1 0 0  2 0 0"/>
  <ComplementaryROI name="far"/>
</Node>)");
  EXPECT_EQ(find<ComplementaryROI>(*all, "far")->indices(), (std::vector<Index>{0, 1, 2}));
}

TEST_F(RoiTest, ComplementaryRejectsBadSets) {
  EXPECT_EQ(errors(R"(<Node name="root">
  <ComplementaryROI name="far" position="0 0 0  1 0 0" nbSet="1" setS1="0 2"/>
</Node>)"),
            "bad.scn:2: error: ComplementaryROI 'far': attribute 'setS1': index 2, but there are "
            "2 points");
  EXPECT_EQ(errors(R"(<Node name="root">
  <ComplementaryROI name="far" position="0 0 0  1 0 0" setS1="0"/>
</Node>)"),
            "bad.scn:2: error: ComplementaryROI 'far': attribute 'setS1': given, but nbSet is 0: "
            "set nbSet to at least 1");
  EXPECT_EQ(errors(R"(<Node name="root">
  <ComplementaryROI name="far" position="0 0 0" nbSet="9"/>
</Node>)"),
            "bad.scn:2: error: ComplementaryROI 'far': attribute 'nbSet': at most 8 sets (setS1 "
            ".. setS8), got 9");
}

}  // namespace
}  // namespace haystack
