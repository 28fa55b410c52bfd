// SceneGraphBuilder: the XML it writes parses back to the element tree it gives (elements,
// attributes, values, line numbers), values are written from their types so that they read back
// exactly, and a scene instantiated from the tree steps as the same scene loaded from its text.

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "framework/base_mechanical_state.h"
#include "framework/scene_graph_builder.h"
#include "tests/fem_scenes.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

using testing::BoxMesh;

class SceneGraphBuilderTest : public testing::DiagnosticsTest {};

void expectSameTree(const SceneElement& a, const SceneElement& b) {
  EXPECT_EQ(a.tag, b.tag);
  EXPECT_EQ(a.line, b.line) << a.tag;
  ASSERT_EQ(a.attributes.size(), b.attributes.size()) << a.tag << " at line " << a.line;
  for (std::size_t i = 0; i < a.attributes.size(); ++i) {
    EXPECT_EQ(a.attributes[i].name, b.attributes[i].name);
    EXPECT_EQ(a.attributes[i].value, b.attributes[i].value) << a.attributes[i].name;
    EXPECT_EQ(a.attributes[i].line, b.attributes[i].line) << a.attributes[i].name;
  }
  ASSERT_EQ(a.children.size(), b.children.size()) << a.tag << " at line " << a.line;
  for (std::size_t i = 0; i < a.children.size(); ++i) expectSameTree(a.children[i], b.children[i]);
}

/// A clamped block sagging under gravity, built in code.
SceneGraphBuilder saggingBlock(const BoxMesh& mesh) {
  SceneGraphBuilder scene;
  scene.comment("a block of " + std::to_string(mesh.tetrahedra.size()) +
                " tetrahedra clamped at x = 0, sagging under its weight");
  scene.root().set("dt", 0.01).set("gravity", Vec3(0, -9.81, 0));
  scene.root().add("DefaultAnimationLoop");
  SceneNodeBuilder& body = scene.root().child("body");
  body.add("EulerImplicitSolver", "ode").set("rayleighMass", 0.1).set("rayleighStiffness", 0.1);
  body.add("SparseLDLSolver", "solver");
  body.comment("the mesh inline: positions in m, each tetrahedron's four nodes");
  body.add("MeshTopology", "topology")
      .set("position", mesh.points)
      .set("tetrahedra", mesh.tetrahedra);
  body.add("MechanicalObject", "dofs");
  body.add("MeshMatrixMass").set("massDensity", 1000).set("lumping", true);
  std::vector<Index> clamped;
  for (int j = 0; j <= mesh.ny; ++j)
    for (int k = 0; k <= mesh.nz; ++k) clamped.push_back(mesh.node(0, j, k));
  body.add("FixedConstraint").set("indices", clamped);
  body.add("TetrahedronFEMForceField", "FEM")
      .set("method", "large")
      .set("youngModulus", 3e4)
      .set("poissonRatio", 0.45);
  return scene;
}

TEST_F(SceneGraphBuilderTest, TheTextParsesBackToTheTree) {
  const BoxMesh mesh(4, 2, 2, 0.2, 0.05, 0.05);
  const SceneGraphBuilder scene = saggingBlock(mesh);
  const std::string xml = scene.xml();
  expectSameTree(parseSceneText(xml, "block.scn").root, scene.description("block.scn").root);
  EXPECT_EQ(xml.rfind("<?xml version=\"1.0\"?>\n<!-- a block of ", 0), 0u) << xml.substr(0, 80);
  // Lines stay within 100 columns, but for a single attribute longer than that.
  std::istringstream lines(xml);
  for (std::string line; std::getline(lines, line);) {
    if (line.size() <= 100) continue;
    EXPECT_EQ(line.find("=\""), line.rfind("=\"")) << "one attribute on an overlong line: " << line;
  }
}

TEST_F(SceneGraphBuilderTest, InstantiatedFromTheTreeItStepsAsItsTextDoes) {
  const BoxMesh mesh(4, 2, 2, 0.2, 0.05, 0.05);
  const SceneGraphBuilder scene = saggingBlock(mesh);
  auto direct = instantiateScene(scene.description("block.scn"), testing::testFactory());
  auto loaded = loadText(scene.xml(), "block.scn");
  direct->step(10);
  loaded->step(10);
  const auto& a = dynamic_cast<Vec3State*>(direct->root().findComponent("/body/dofs"))->x();
  const auto& b = dynamic_cast<Vec3State*>(loaded->root().findComponent("/body/dofs"))->x();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]) << i;
  EXPECT_LT(a[mesh.node(4, 2, 2)].y(), mesh.points[mesh.node(4, 2, 2)].y() - 1e-4) << "it sags";
}

TEST_F(SceneGraphBuilderTest, ValuesAreWrittenFromTheirTypesAndReadBackExactly) {
  EXPECT_EQ(SceneValue(0.1).text(), "0.1");
  EXPECT_EQ(SceneValue(1.0 / 3).text(), "0.3333333333333333");
  EXPECT_EQ(std::stod(SceneValue(1.0 / 3).text()), 1.0 / 3);
  EXPECT_EQ(SceneValue(-2.5e-7).text(), "-2.5e-7");
  EXPECT_EQ(SceneValue(7.5e10).text(), "7.5e10");
  EXPECT_EQ(SceneValue(1e100).text(), "1e100");
  EXPECT_EQ(SceneValue::number(1.0 / 3 * 1e-12, 3).text(), "3.33e-13");
  EXPECT_EQ(SceneValue(3).text(), "3");
  EXPECT_EQ(SceneValue(Index(12)).text(), "12");
  EXPECT_EQ(SceneValue(true).text(), "true");
  EXPECT_EQ(SceneValue("large").text(), "large");
  EXPECT_EQ(SceneValue(Vec3(0, -9.81, 0.5)).text(), "0 -9.81 0.5");
  EXPECT_EQ(SceneValue(std::vector<double>{1, 2.5}).text(), "1 2.5");
  EXPECT_EQ(SceneValue(std::vector<Index>{0, 4, 7}).text(), "0 4 7");
  EXPECT_EQ(SceneValue(std::vector<std::array<Index, 3>>{{0, 1, 2}, {2, 1, 3}}).text(),
            "0 1 2 2 1 3");
  EXPECT_EQ(SceneValue::number(M_PI, 9).text(), "3.14159265");
  EXPECT_EQ(SceneValue::number(Vec3(1.0 / 3, 2, 0.1), 3).text(), "0.333 2 0.1");
  // Text is escaped in the file and kept as given in the tree.
  SceneGraphBuilder scene;
  scene.root().add("MeshGmshLoader", "loader").set("filename", "a&b \"c\" <d>.msh");
  EXPECT_NE(scene.xml().find("filename=\"a&amp;b &quot;c&quot; &lt;d&gt;.msh\""), std::string::npos)
      << scene.xml();
  const auto parsed = parseSceneText(scene.xml(), "x.scn");
  EXPECT_EQ(parsed.root.children.at(0).attributes.at(1).value, "a&b \"c\" <d>.msh");
  expectSameTree(parsed.root, scene.description("x.scn").root);
}

TEST_F(SceneGraphBuilderTest, AnEmptyNodeClosesItself) {
  SceneGraphBuilder scene;
  scene.root().child("empty");
  EXPECT_EQ(scene.xml(),
            "<?xml version=\"1.0\"?>\n<Node name=\"root\">\n  <Node name=\"empty\"/>\n</Node>\n");
}

TEST(SceneGraphBuilderDeathTest, AnAttributeSetTwiceIsTheBuildersMistake) {
  SceneGraphBuilder scene;
  auto& c = scene.root().add("MechanicalObject", "dofs");
  EXPECT_DEATH(c.set("name", "again"), "attribute 'name' set twice");
}

}  // namespace
}  // namespace haystack
