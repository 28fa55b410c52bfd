// BarycentricMapping and IdentityMapping on their own: the derivative harness (J against finite
// differences, Jᵀ its adjoint, getJ and the mapped velocity agreeing), barycentric coordinates
// reproduce an affine motion exactly, points outside the mesh are reported, the search agrees
// with a brute-force one, and malformed set-ups are errors.

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "components/mapping/barycentric_mapping.h"
#include "components/mapping/identity_mapping.h"
#include "tests/derivative_checks.h"
#include "tests/mapping/tet_block.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

using components::BarycentricMapping;

class MappingTest : public testing::DiagnosticsTest {
 protected:
  std::string errors(const std::string& xml) {
    std::string text = loadError(xml);
    if (!text.empty() && text.back() == '\n') text.pop_back();
    return text;
  }
};

/// A 3 x 2 x 2 block of tetrahedra 0.1 m apart, and below it a node of points mapped to it by
/// a BarycentricMapping.
SceneGraphBuilder mappedBlockScene(const std::vector<Vec3>& points) {
  const testing::TetBlock block(3, 2, 2, 0.1);
  SceneGraphBuilder scene;
  scene.root().set("gravity", Vec3(0, 0, 0));
  SceneNodeBuilder& body = scene.root().child("Block");
  body.add("MeshTopology", "topo")
      .set("position", block.points)
      .set("tetrahedra", block.tetrahedra);
  body.add("MechanicalObject", "dofs");
  SceneNodeBuilder& mapped = body.child("Points");
  mapped.add("MechanicalObject", "points").set("position", points);
  mapped.add("BarycentricMapping", "map");
  return scene;
}

std::vector<Vec3> randomPoints(std::mt19937& rng, int n, const Vec3& lo, const Vec3& hi) {
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Vec3> out;
  for (int i = 0; i < n; ++i)
    out.push_back(lo + Vec3(u(rng), u(rng), u(rng)).cwiseProduct(hi - lo));
  return out;
}

template <class T>
T* find(Scene& scene, const std::string& path) {
  auto* c = dynamic_cast<T*>(scene.root().findComponent(path));
  EXPECT_NE(c, nullptr) << path;
  return c;
}

TEST_F(MappingTest, Derivatives_BarycentricMapping_Vec3d) {
  std::mt19937 rng(1);
  auto scene =
      load(mappedBlockScene(randomPoints(rng, 40, Vec3(0.01, 0.01, 0.01), Vec3(0.29, 0.19, 0.19))));
  auto* map = find<BarycentricMapping>(*scene, "/Block/Points/map");
  EXPECT_EQ(map->input(), scene->root().findComponent("/Block/dofs")) << "default input: @../";
  EXPECT_EQ(map->output(), scene->root().findComponent("/Block/Points/points"));
  EXPECT_EQ(map->outsideCount(), 0u);
  // Linear in the input positions: the differences are exact up to rounding.
  testing::expectMappingDerivatives(*map, 1e-9);
}

TEST_F(MappingTest, Derivatives_IdentityMapping_Vec3d) {
  const testing::TetBlock block(1, 1, 1, 0.1);
  SceneGraphBuilder builder;
  builder.root().set("gravity", Vec3(0, 0, 0));
  builder.root().add("MechanicalObject", "dofs").set("position", block.points);
  SceneNodeBuilder& copy_node = builder.root().child("Copy");
  copy_node.add("MechanicalObject", "copy").set("position", block.points);
  copy_node.add("IdentityMapping", "map").set("input", "@../dofs").set("output", "@copy");
  auto scene = load(builder);
  auto* map = find<BaseMapping>(*scene, "/Copy/map");
  testing::expectMappingDerivatives(*map, 1e-9);
  auto* dofs = find<Vec3State>(*scene, "/dofs");
  auto* copy = find<Vec3State>(*scene, "/Copy/copy");
  dofs->x()[3] += Vec3(0.5, 0, 0);
  map->apply();
  EXPECT_EQ(copy->x(), dofs->x());
}

TEST_F(MappingTest, BarycentricReproducesAnAffineMotionExactly) {
  std::mt19937 rng(2);
  // Points inside, and two outside (extrapolated: affine motions are still reproduced).
  auto points = randomPoints(rng, 48, Vec3(0, 0, 0), Vec3(0.3, 0.2, 0.2));
  points.push_back(Vec3(0.35, 0.1, 0.1));
  points.push_back(Vec3(-0.02, 0.25, 0.1));
  auto scene = load(mappedBlockScene(points));
  auto* map = find<BarycentricMapping>(*scene, "/Block/Points/map");
  auto* dofs = find<Vec3State>(*scene, "/Block/dofs");
  auto* out = find<Vec3State>(*scene, "/Block/Points/points");
  EXPECT_EQ(map->outsideCount(), 2u);
  EXPECT_NEAR(map->largestOutsideDistance(), std::sqrt(0.02 * 0.02 + 0.05 * 0.05), 1e-12);
  bool reported = false;
  for (const auto& d : seen())
    reported |= d.severity == Severity::kInfo &&
                d.message.find(
                    "2 of 50 points are outside the tetrahedra of /Block/topo: mapped "
                    "to the nearest tetrahedron with extrapolated coordinates "
                    "(largest distance 0.0538") == 0;
  EXPECT_TRUE(reported) << "points outside the mesh are reported";
  for (std::size_t i = 0; i < points.size(); ++i)
    EXPECT_LT((out->x()[i] - points[i]).norm(), 1e-14) << "bound where it was, point " << i;

  Mat3 A;
  A << 1.1, 0.2, -0.1, 0.05, 0.9, 0.3, -0.2, 0.1, 1.3;
  const Vec3 t(0.3, -0.2, 0.05);
  Mat3 B;
  B << 0.0, -1.0, 0.5, 1.0, 0.0, 0.2, -0.3, 0.4, 0.0;
  for (Index i = 0; i < dofs->size(); ++i) {
    const Vec3 p = dofs->x()[i];
    dofs->x()[i] = A * p + t;
    dofs->vec(DerivVec::kVelocity)[i] = B * p + t;
  }
  map->apply();
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_LT((out->x()[i] - (A * points[i] + t)).norm(), 1e-13) << "point " << i;
    EXPECT_LT((out->v()[i] - (B * points[i] + t)).norm(), 1e-13) << "point " << i;
  }
}

TEST_F(MappingTest, GridSearchAgreesWithBruteForce) {
  // A jittered mesh so that cells and tetrahedra do not line up, and points all around it.
  testing::TetBlock block(6, 5, 4, 0.1);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-0.02, 0.02);
  for (auto& p : block.points) p += Vec3(jitter(rng), jitter(rng), jitter(rng));
  const auto points = randomPoints(rng, 500, Vec3(-0.1, -0.1, -0.1), Vec3(0.7, 0.6, 0.5));
  SceneGraphBuilder builder;
  builder.root().set("gravity", Vec3(0, 0, 0));
  builder.root()
      .add("MeshTopology", "topo")
      .set("position", block.points)
      .set("tetrahedra", block.tetrahedra);
  builder.root().add("MechanicalObject", "dofs");
  SceneNodeBuilder& mapped = builder.root().child("Points");
  mapped.add("MechanicalObject", "points").set("position", points);
  mapped.add("BarycentricMapping", "map");
  auto scene = load(builder);
  auto* map = find<BarycentricMapping>(*scene, "/Points/map");
  const auto& x = block.points;
  int inside = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& e = map->embeddings()[i];
    const double smallest = *std::min_element(e.weights.begin(), e.weights.end());
    // Brute force: is there a tetrahedron containing the point?
    bool contained = false;
    for (const auto& t : block.tetrahedra) {
      Mat3 m;
      m << x[t[1]] - x[t[0]], x[t[2]] - x[t[0]], x[t[3]] - x[t[0]];
      const Vec3 b = m.inverse() * (points[i] - x[t[0]]);
      contained |= b.minCoeff() >= -1e-12 && 1 - b.sum() >= -1e-12;
    }
    EXPECT_EQ(contained, smallest >= -1e-12) << "point " << i;
    inside += contained;
    Vec3 p = Vec3::Zero();
    for (int k = 0; k < 4; ++k) p += e.weights[k] * x[e.nodes[k]];
    EXPECT_LT((p - points[i]).norm(), 1e-13);
  }
  EXPECT_GT(inside, 100);
  EXPECT_GT(static_cast<int>(map->outsideCount()), 100);
}

TEST_F(MappingTest, InstancesAndReinitShareTheBinding) {
  std::mt19937 rng(5);
  const auto description =
      mappedBlockScene(randomPoints(rng, 30, Vec3(0, 0, 0), Vec3(0.3, 0.2, 0.2)))
          .description("shared.scn");
  SceneOptions options;
  options.resources = std::make_shared<ResourceCache>();
  auto a = instantiateScene(description, testing::testFactory(), options);
  auto b = instantiateScene(description, testing::testFactory(), options);
  auto* map_a = find<BarycentricMapping>(*a, "/Block/Points/map");
  auto* map_b = find<BarycentricMapping>(*b, "/Block/Points/map");
  EXPECT_EQ(&map_a->embeddings(), &map_b->embeddings()) << "one binding for both instances";
  const auto* before = &map_a->embeddings();
  a->reinit();
  EXPECT_EQ(&map_a->embeddings(), before) << "reinit() with the same points finds it again";
}

TEST_F(MappingTest, MalformedSetUpsAreErrors) {
  EXPECT_EQ(errors(R"(<Node name="root">
  <MechanicalObject name="dofs" position="0 0 0  1 0 0  0 1 0  0 0 1"/>
  <Node name="Points">
    <MechanicalObject name="points" position="0.1 0.1 0.1"/>
    <BarycentricMapping name="map"/>
  </Node>
</Node>)"),
            "bad.scn:5: error: BarycentricMapping 'map': no topology in the input's node / or "
            "above (add a "
            "MeshTopology or TetrahedronSetTopologyContainer beside /dofs)");
  EXPECT_EQ(errors(R"(<Node name="root">
  <MeshTopology name="topo" position="0 0 0  1 0 0  0 1 0" triangles="0 1 2"/>
  <MechanicalObject name="dofs"/>
  <Node name="Points">
    <MechanicalObject name="points" position="0.1 0.1 0"/>
    <BarycentricMapping name="map"/>
  </Node>
</Node>)"),
            "bad.scn:6: error: BarycentricMapping 'map': /topo has no tetrahedra: only "
            "tetrahedral meshes are supported");
  EXPECT_EQ(errors(R"(<Node name="root">
  <Node name="Points">
    <MechanicalObject name="points" position="0.1 0.1 0.1"/>
    <BarycentricMapping name="map"/>
  </Node>
</Node>)"),
            "bad.scn:4: error: BarycentricMapping 'map': no input: no MechanicalObject in the "
            "parent node /; give input=\"@path\"");
  EXPECT_EQ(errors(R"(<Node name="root">
  <MechanicalObject name="points" position="0.1 0.1 0.1"/>
  <BarycentricMapping name="map"/>
</Node>)"),
            "bad.scn:3: error: BarycentricMapping 'map': no input: this node has no parent; give "
            "input=\"@path\"");
  EXPECT_EQ(errors(R"(<Node name="root">
  <MechanicalObject name="dofs" position="0 0 0"/>
  <Node name="Points">
    <BarycentricMapping name="map" input="@../nodofs"/>
  </Node>
</Node>)"),
            "bad.scn:4: error: BarycentricMapping 'map': attribute 'input': no component "
            "\"../nodofs\" for link \"@../nodofs\" (did you mean \"../dofs\"?)");
  EXPECT_EQ(errors(R"(<Node name="root">
  <MechanicalObject name="dofs" position="0 0 0  1 0 0"/>
  <Node name="Copy">
    <MechanicalObject name="copy" position="0 0 0"/>
    <IdentityMapping name="map"/>
  </Node>
</Node>)"),
            "bad.scn:5: error: IdentityMapping 'map': the output /Copy/copy has 1 point and the "
            "input /dofs has 2 points: an IdentityMapping needs the same number");
}

}  // namespace
}  // namespace haystack
