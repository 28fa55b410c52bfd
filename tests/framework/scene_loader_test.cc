// The XML scene loader: SOFA's syntax, links, src, context templates, aliases, the accepted
// SOFA visual components, and errors that name the file, line, component and attribute.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "components/state/mechanical_object.h"
#include "framework/base_linear_solver.h"
#include "framework/base_ode_solver.h"
#include "framework/scene.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

using testing::DiagnosticsTest;

class SceneLoaderTest : public DiagnosticsTest {};

TEST_F(SceneLoaderTest, BuildsTheGraphWithContextInheritance) {
  auto scene = loadText(R"(<?xml version="1.0"?>
<Node name="root" dt="0.02" gravity="0 0 -10">
  <Node name="Liver">
    <MechanicalObject name="dofs" position="0 0 0 1 0 0"/>
    <Node name="Child" gravity="1 2 3">
      <MechanicalObject name="inner" position="0 0 0"/>
    </Node>
  </Node>
</Node>)");
  Node& root = scene->root();
  EXPECT_DOUBLE_EQ(root.dt(), 0.02);
  Node* liver = root.findNode("Liver");
  ASSERT_NE(liver, nullptr);
  EXPECT_EQ(liver->path(), "/Liver");
  EXPECT_DOUBLE_EQ(liver->dt(), 0.02);
  EXPECT_EQ(liver->gravity(), Vec3(0, 0, -10));
  Node* child = root.findNode("/Liver/Child");
  ASSERT_NE(child, nullptr);
  EXPECT_EQ(child->gravity(), Vec3(1, 2, 3));
  EXPECT_EQ(child->findNode("../..")->path(), "/");
  auto* dofs = dynamic_cast<BaseMechanicalState*>(root.findComponent("/Liver/dofs"));
  ASSERT_NE(dofs, nullptr);
  EXPECT_EQ(dofs->size(), 2u);
  EXPECT_EQ(dofs->path(), "/Liver/dofs");
  EXPECT_EQ(child->findComponent("dofs"), dofs) << "a bare name searches up the ancestors";
  EXPECT_EQ(child->findComponent("../dofs"), dofs);
  EXPECT_EQ(root.findComponent("Liver/Child/inner")->name(), "inner");
  EXPECT_EQ(root.findComponent("nothing"), nullptr);
}

TEST_F(SceneLoaderTest, ResolvesFieldLinksComponentLinksAndSrc) {
  auto scene = loadText(R"(<Node name="root">
  <Node name="A">
    <MechanicalObject name="source" position="0 0 0 1 2 3" velocity="0 0 1 0 0 2"/>
  </Node>
  <Node name="B">
    <MechanicalObject name="linked" position="@../A/source.position"/>
    <MechanicalObject name="copied" src="@../A/source"/>
    <MechanicalObject name="previous" position="@[-1].position"/>
    <CGLinearSolver name="cg"/>
    <EulerImplicitSolver name="ode" linearSolver="@cg"/>
  </Node>
</Node>)");
  Node& b = *scene->root().findNode("B");
  auto* source = dynamic_cast<Vec3State*>(scene->root().findComponent("/A/source"));
  auto* linked = dynamic_cast<Vec3State*>(b.findComponent("linked"));
  auto* copied = dynamic_cast<Vec3State*>(b.findComponent("copied"));
  auto* previous = dynamic_cast<Vec3State*>(b.findComponent("previous"));
  ASSERT_TRUE(source && linked && copied && previous);
  EXPECT_EQ(linked->x(), source->x());
  EXPECT_EQ(copied->x(), source->x());
  EXPECT_EQ(copied->v(), source->v()) << "src copies every field of the same name";
  EXPECT_EQ(previous->x(), copied->x()) << "[-1] is the component just before";
  EXPECT_EQ(linked->findField("position")->linkText(), "@../A/source.position");
  auto* ode = b.findComponent("ode");
  ASSERT_NE(ode, nullptr);
  EXPECT_EQ(ode->findLink("linearSolver")->target(), b.findComponent("cg"));
}

TEST_F(SceneLoaderTest, FindsTheTemplateFromTheContextAndAcceptsAliases) {
  auto scene = loadText(R"(<Node name="root" gravity="0 0 0">
  <Node name="Needle">
    <MechanicalObject name="frames" template="Rigid3" position="0 0 0 0 0 0 1"/>
    <UniformMass name="mass" totalMass="2"/>
    <FixedConstraint name="fix" indices="0"/>
  </Node>
  <Node name="Points">
    <MechanicalObject name="points" template="Vec3" position="0 0 0"/>
    <FixedProjectiveConstraint name="fix" indices="0"/>
  </Node>
</Node>)");
  Node& root = scene->root();
  EXPECT_EQ(root.findComponent("/Needle/frames")->templateName(), "Rigid3d");
  EXPECT_EQ(root.findComponent("/Needle/mass")->templateName(), "Rigid3d")
      << "no template given: the one of the node's MechanicalObject";
  EXPECT_EQ(root.findComponent("/Needle/fix")->templateName(), "Rigid3d");
  EXPECT_EQ(root.findComponent("/Points/fix")->templateName(), "Vec3d");
  EXPECT_EQ(root.findComponent("/Needle/fix")->className(), "FixedConstraint")
      << "messages name the class as the user wrote it";
}

TEST_F(SceneLoaderTest, GivesDefaultNamesLikeSofa) {
  auto scene = loadText(R"(<Node name="root">
  <MechanicalObject position="0 0 0"/>
  <MechanicalObject position="1 1 1"/>
</Node>)");
  const auto& components = scene->root().components();
  ASSERT_GE(components.size(), 2u);
  EXPECT_EQ(components[0]->name(), "mechanicalObject");
  EXPECT_EQ(components[1]->name(), "mechanicalObject2");
}

TEST_F(SceneLoaderTest, AcceptsSofaVisualComponentsAndReportsThemOnceAsInfo) {
  auto scene = loadText(R"(<Node name="root">
  <RequiredPlugin name="SofaOpenglVisual"/>
  <VisualStyle displayFlags="showBehaviorModels showForceFields"/>
  <InteractiveCamera position="0 0 10"/>
  <LightManager/>
  <Node name="visu">
    <OglModel name="visual" src="@../loader" color="red"/>
    <OglModel name="visual2" color="blue"/>
  </Node>
</Node>)");
  int oglmodel_infos = 0;
  int infos = 0;
  for (const auto& d : seen()) {
    if (d.severity != Severity::kInfo) continue;
    ++infos;
    if (d.message.find("OglModel") != std::string::npos) ++oglmodel_infos;
  }
  EXPECT_EQ(oglmodel_infos, 1) << "reported once per class";
  EXPECT_GE(infos, 5);
  EXPECT_EQ(scene->root().findNode("visu")->components().size(), 0u);
}

TEST_F(SceneLoaderTest, AddsADefaultAnimationLoop) {
  auto scene = loadText(R"(<Node name="root"><MechanicalObject position="0 0 0"/></Node>)");
  scene->step();
  EXPECT_DOUBLE_EQ(scene->time(), 0.01);
}

TEST_F(SceneLoaderTest, ReportsEveryErrorWithFileAndLine) {
  const std::string error = loadError(R"(<Node name="root">
  <MechanicalObjet name="dofs"/>
  <UniformMass name="mass"
               totalMas="3"/>
  <Node name="n" dt="-1"/>
</Node>)");
  EXPECT_NE(error.find("bad.scn:2: error: unknown component \"MechanicalObjet\" (did you mean "
                       "\"MechanicalObject\"?)"),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("bad.scn:4: error: UniformMass 'mass': unknown attribute 'totalMas' (did "
                       "you mean \"totalMass\"?)"),
            std::string::npos)
      << "the line of the attribute, not of the element: " << error;
  EXPECT_NE(error.find("bad.scn:5: error: Node 'n': attribute 'dt': expected a positive number, "
                       "got \"-1\""),
            std::string::npos)
      << error;
}

TEST_F(SceneLoaderTest, ReportsDanglingLinksWithSuggestions) {
  const std::string error = loadError(R"(<Node name="root">
  <MechanicalObject name="dofs" position="0 0 0"/>
  <MechanicalObject name="other" position="@dofz.position"/>
  <MechanicalObject name="third" position="@dofs.positon"/>
  <CGLinearSolver name="cg"/>
  <EulerImplicitSolver linearSolver="@dofs"/>
</Node>)");
  EXPECT_NE(error.find("bad.scn:3: error: MechanicalObject 'other': attribute 'position': no "
                       "component \"dofz\" for link \"@dofz.position\" (did you mean \"dofs\"?)"),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("bad.scn:4: error: MechanicalObject 'third': attribute 'position': "
                       "MechanicalObject 'dofs' has no field 'positon' (did you mean "
                       "\"position\"?)"),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("bad.scn:6: error: EulerImplicitSolver 'eulerImplicitSolver': attribute "
                       "'linearSolver': \"@dofs\" is MechanicalObject 'dofs', expected a linear "
                       "solver"),
            std::string::npos)
      << error;
}

TEST_F(SceneLoaderTest, RejectsMalformedXmlAndAWrongRoot) {
  EXPECT_NE(loadError("<Node name=\"root\">\n  <MechanicalObject>\n</Node>")
                .find("InputError: bad.scn:2: error: malformed XML: mismatched end tag"),
            std::string::npos);
  EXPECT_NE(loadError("<Scene/>").find("the root element is <Scene>, expected <Node>"),
            std::string::npos);
  try {
    parseSceneFile("/nonexistent/scene.scn");
    FAIL() << "a missing file must throw";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/scene.scn: error: cannot open the scene file");
  }
}

// A 1 GiB scene (sparse on disk: made at once) is refused before it is read.
TEST_F(SceneLoaderTest, RefusesAFileLargerThanTheLimitBeforeReadingIt) {
  const std::string path = ::testing::TempDir() + "/one_gibibyte.scn";
  {
    std::ofstream out(path, std::ios::binary);
    out << "<Node name=\"root\" gravity=\"";
  }
  std::filesystem::resize_file(path, std::uintmax_t{1} << 30);
  try {
    parseSceneFile(path);
    FAIL() << "a 1 GiB scene must be refused";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              path +
                  ": error: the scene file has 1073741824 bytes, more than the 256 MiB a "
                  "scene may have (put large data in mesh files)");
  }
  std::filesystem::remove(path);
}

TEST_F(SceneLoaderTest, SceneEditableFromCode) {
  // Build without init, edit a parameter from code, then init: the planner's way of editing.
  auto scene = instantiateScene(parseSceneText(R"(<Node name="root" gravity="0 0 0">
  <EulerImplicitSolver/><CGLinearSolver iterations="100" tolerance="1e-12" threshold="1e-30"/>
  <MechanicalObject name="dofs" position="0 0 0"/>
  <UniformMass totalMass="1"/>
  <ConstantForceField name="push" force="1 0 0"/>
</Node>)",
                                               "edit.scn"),
                                testing::testFactory(), SceneOptions{nullptr, false, nullptr});
  auto* push = scene->root().findComponent("push");
  std::string error;
  ASSERT_TRUE(push->findField("force")->read("2 0 0", error));
  scene->init();
  scene->step();
  auto* dofs = dynamic_cast<Vec3State*>(scene->root().findComponent("dofs"));
  const double h = 0.01;
  EXPECT_NEAR(dofs->v()[0].x(), 2.0 * h, 1e-12);  // a = F/m
  // Edit after init: reinit applies it and restarts from the initial state.
  ASSERT_TRUE(push->findField("force")->read("4 0 0", error));
  scene->reinit();
  EXPECT_DOUBLE_EQ(scene->time(), 0.0);
  scene->reset();
  scene->step();
  EXPECT_NEAR(dofs->v()[0].x(), 4.0 * h, 1e-12);
}

TEST_F(SceneLoaderTest, ReinitReportsAnEditedValueOutOfRange) {
  auto scene = loadText(R"(<Node name="root">
  <MechanicalObject name="dofs" position="0 0 0 1 0 0"/>
  <FixedConstraint name="fix" indices="0"/>
</Node>)",
                        "reinit.scn");
  std::string error;
  ASSERT_TRUE(scene->root().findComponent("fix")->findField("indices")->read("0 5", error));
  expectDiagnostic(
      "reinit.scn:3: error: FixedConstraint 'fix': attribute 'indices': index 5 is out of range");
  EXPECT_THROW(scene->reinit(), SceneError);
}

}  // namespace
}  // namespace haystack

namespace haystack {
namespace {

class SourceLinkTest : public testing::DiagnosticsTest {};

TEST_F(SourceLinkTest, ALoadersTransformIsAppliedOnceThroughSrc) {
  SceneGraphBuilder builder;
  builder.root()
      .add("MeshGmshLoader", "loader")
      .set("filename", std::string(HAYSTACK_TEST_DATA_DIR) + "/meshes/cube_v22.msh")
      .set("translation", Vec3(10, 0, 0));
  builder.root().add("TetrahedronSetTopologyContainer", "topology").set("src", "@loader");
  builder.root().add("MechanicalObject", "dofs").set("src", "@loader");
  auto scene = load(builder);
  auto* dofs = dynamic_cast<Vec3State*>(scene->root().findComponent("dofs"));
  ASSERT_NE(dofs, nullptr);
  ASSERT_GT(dofs->size(), 0u);
  double min_x = 1e9;
  for (const auto& p : dofs->x()) min_x = std::min(min_x, p.x());
  EXPECT_DOUBLE_EQ(min_x, 10.0) << "translated by the loader, not a second time by the object";
  EXPECT_FALSE(dofs->findField("translation")->isSet());
}

}  // namespace
}  // namespace haystack

namespace haystack {
namespace {

class NodeLinkTest : public testing::DiagnosticsTest {};

TEST_F(NodeLinkTest, ALinkToANodeTakesItsComponentOfTheRightKind) {
  auto scene = loadText(R"(<Node name="root">
  <Node name="A"><MechanicalObject name="dofs" position="0 0 0"/><CGLinearSolver name="cg"/></Node>
  <Node name="B">
    <EulerImplicitSolver name="ode" linearSolver="@../A/"/>
    <MechanicalObject position="0 0 0"/>
  </Node>
</Node>)");
  EXPECT_EQ(scene->root().findComponent("/B/ode")->findLink("linearSolver")->target(),
            scene->root().findComponent("/A/cg"));
  const std::string error = loadError(R"(<Node name="root">
  <Node name="C"><MechanicalObject position="0 0 0"/></Node>
  <EulerImplicitSolver name="ode" linearSolver="@C/"/>
</Node>)");
  EXPECT_NE(error.find("bad.scn:3: error: EulerImplicitSolver 'ode': attribute 'linearSolver': "
                       "node /C (from \"@C/\") has no linear solver"),
            std::string::npos)
      << error;
}

}  // namespace
}  // namespace haystack
