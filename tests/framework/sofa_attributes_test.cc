// SOFA's own attributes, as its example scenes write them: drawing flags and bookkeeping are
// accepted and reported once as information (a misspelling is still an error with the closest
// name); the Node's `time`, `sleeping` and six-number `bbox`, and MechanicalObject's one-number
// transforms, `restScale`, `translation2`/`rotation2` and `useTopology` do what SOFA does.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "components/odesolver/euler_implicit_solver.h"
#include "framework/base_force_field.h"
#include "framework/base_mass.h"
#include "framework/base_mechanical_state.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

class SofaAttributesTest : public testing::DiagnosticsTest {
 protected:
  MechanicalState<Vec3Types>& state(Scene& scene, const std::string& path) {
    auto* s = dynamic_cast<MechanicalState<Vec3Types>*>(scene.root().findComponent(path));
    EXPECT_NE(s, nullptr) << path;
    return *s;
  }
};

TEST_F(SofaAttributesTest, DrawingAndBookkeepingAttributesAreAcceptedAndReportedOnce) {
  auto scene = loadText(R"(<Node name="root" dt="0.01" showBoundingTree="0" bbox="-1 -1 -1 1 1 1"
      gravity="0 -9.81 0" time="0" showBehaviorModels="1">
  <DefaultAnimationLoop computeBoundingBox="false" parallelODESolving="true"/>
  <Node name="A" showForceFields="1">
    <EulerImplicitSolver computeResidual="false" componentState="Valid"/>
    <CGLinearSolver iterations="25" tolerance="1e-9" threshold="1e-9"/>
    <MechanicalObject name="dofs" position="0 0 0  1 0 0" showObject="1" showObjectScale="5"
                      drawMode="1" showColor="1 0 0 1" bbox="0 0 0 1 1 1"/>
    <UniformMass totalMass="1"/>
  </Node>
  <Node name="B">
    <MechanicalObject name="dofs" position="0 0 0" showObject="true"/>
  </Node>
</Node>)");
  int show_object = 0, inert = 0;
  for (const auto& d : seen()) {
    if (d.severity != Severity::kInfo) continue;
    if (d.message.find("accepted and ignored") != std::string::npos) ++inert;
    if (d.message.find("attribute 'showObject' accepted and ignored") != std::string::npos)
      ++show_object;
  }
  EXPECT_EQ(show_object, 1) << "once per class and attribute, not per object";
  EXPECT_GE(inert, 9);
  scene->step(3);
  EXPECT_LT(state(*scene, "/A/dofs").x()[0].y(), 0.0) << "it simulates as without them";
}

TEST_F(SofaAttributesTest, AMisspeltSofaAttributeIsStillAnError) {
  EXPECT_EQ(loadError(R"(<Node name="root">
  <MechanicalObject position="0 0 0" showObjet="1"/>
</Node>)"),
            "bad.scn:2: error: MechanicalObject 'mechanicalObject': unknown attribute "
            "'showObjet' (did you mean \"showObject\"?)\n");
  EXPECT_NE(
      loadError(R"(<Node name="root" bbox="0 0 0">
</Node>)")
          .find("attribute 'bbox': expected 6 numbers (xmin ymin zmin xmax ymax zmax), got 3"),
      std::string::npos);
}

TEST_F(SofaAttributesTest, NodeTimeIsWhereTheRunStarts) {
  auto scene = loadText(R"(<Node name="root" dt="0.5" time="2.5">
  <MechanicalObject position="0 0 0"/>
</Node>)");
  EXPECT_DOUBLE_EQ(scene->time(), 2.5);
  scene->step(2);
  EXPECT_DOUBLE_EQ(scene->time(), 3.5);
  scene->reset();
  EXPECT_DOUBLE_EQ(scene->time(), 2.5);
  expectDiagnostic("attribute 'time': only the root's is read \\(0 s\\); this node's 1 s");
  loadText(R"(<Node name="root"><Node name="child" time="1"/></Node>)");
}

TEST_F(SofaAttributesTest, ASleepingNodeIsLeftOutOfTheSimulation) {
  auto scene = loadText(R"(<Node name="root" gravity="0 -10 0">
  <Node name="Awake">
    <EulerImplicitSolver/>
    <CGLinearSolver iterations="25" tolerance="1e-12" threshold="1e-12"/>
    <MechanicalObject name="dofs" position="0 0 0"/>
    <UniformMass totalMass="1"/>
  </Node>
  <Node name="Asleep" sleeping="1">
    <EulerImplicitSolver/>
    <CGLinearSolver iterations="25" tolerance="1e-12" threshold="1e-12"/>
    <MechanicalObject name="dofs" position="0 0 0"/>
    <UniformMass totalMass="1"/>
  </Node>
</Node>)");
  scene->step(5);
  EXPECT_LT(state(*scene, "/Awake/dofs").x()[0].y(), -1e-3);
  EXPECT_EQ(state(*scene, "/Asleep/dofs").x()[0].y(), 0.0);
}

TEST_F(SofaAttributesTest, MechanicalObjectTransformsAsSofaParsesThem) {
  // dx/dy/dz, rx/ry/rz and the uniform scale are SOFA's one-number forms; restScale scales the
  // rest positions taken after the transform; rotation2/translation2 move the positions after.
  auto scene = loadText(R"(<Node name="root" gravity="0 0 0">
  <MechanicalObject name="a" position="1 0 0  0 1 0" scale="2" rz="90" dx="1" dz="0.5"/>
  <MechanicalObject name="b" position="1 0 0" restScale="0.5"/>
  <MechanicalObject name="c" position="1 0 0" translation2="0 0 3"/>
  <MechanicalObject name="d" position="1 0 0" rest_position="4 0 0" translation="1 0 0"/>
</Node>)");
  const auto& a = state(*scene, "a");
  // (1,0,0) scaled by 2, turned 90° about z: (0,2,0), moved by (1,0,0.5).
  EXPECT_NEAR((a.x()[0] - Vec3(1, 2, 0.5)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((a.x()[1] - Vec3(-1, 0, 0.5)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((a.x0()[0] - a.x()[0]).norm(), 0.0, 1e-15);
  const auto& b = state(*scene, "b");
  EXPECT_EQ(b.x()[0], Vec3(1, 0, 0));
  EXPECT_EQ(b.x0()[0], Vec3(0.5, 0, 0));
  const auto& c = state(*scene, "c");
  EXPECT_EQ(c.x()[0], Vec3(1, 0, 3));
  EXPECT_EQ(c.x0()[0], Vec3(1, 0, 0)) << "rest taken before translation2";
  const auto& d = state(*scene, "d");
  EXPECT_EQ(d.x()[0], Vec3(2, 0, 0));
  EXPECT_EQ(d.x0()[0], Vec3(4, 0, 0)) << "a given rest position is not transformed (SOFA)";
  EXPECT_NE(loadError(R"(<Node name="root">
  <MechanicalObject position="0 0 0" translation="1 0 0" dx="1"/>
</Node>)")
                .find("attribute 'translation': given together with dx/dy/dz: give one form"),
            std::string::npos);
}

TEST_F(SofaAttributesTest, UseTopologyFalseKeepsTheTopologysPointsOut) {
  auto scene = loadText(R"(<Node name="root">
  <MeshTopology position="0 0 0  1 0 0" lines="0 1"/>
  <MechanicalObject name="with"/>
  <Node name="N">
    <MeshTopology position="0 0 0  1 0 0" lines="0 1"/>
    <MechanicalObject name="without" useTopology="false" size="1"/>
  </Node>
</Node>)");
  EXPECT_EQ(state(*scene, "with").size(), 2u);
  EXPECT_EQ(state(*scene, "/N/without").size(), 1u);
}

TEST_F(SofaAttributesTest, LinearSolversTakeSofasMatrixTemplates) {
  // SOFA names the assembled matrix type as the template; the same solvers run here.
  struct Solver {
    const char* class_name;
    SceneAttributes attributes;
  };
  for (const Solver& solver :
       {Solver{"CGLinearSolver",
               {{"template", "CompressedRowSparseMatrixMat3x3d"},
                {"iterations", 50},
                {"tolerance", 1e-12},
                {"threshold", 1e-12}}},
        Solver{"CGLinearSolver",
               {{"template", "CompressedRowSparseMatrixd"},
                {"iterations", 50},
                {"tolerance", 1e-12},
                {"threshold", 1e-12}}},
        Solver{"SparseLDLSolver", {{"template", "CompressedRowSparseMatrix"}}},
        Solver{"SparseLDLSolver", {{"template", "CompressedRowSparseMatrixMat3x3d"}}}}) {
    SceneGraphBuilder builder;
    builder.root().set("gravity", Vec3(0, -10, 0));
    builder.root().add("EulerImplicitSolver");
    builder.root().add(solver.class_name).set(solver.attributes);
    builder.root().add("MechanicalObject", "dofs").set("position", Vec3(0, 0, 0));
    builder.root().add("UniformMass").set("totalMass", 1);
    auto scene = load(builder);
    scene->step();
    EXPECT_NEAR(state(*scene, "dofs").v()[0].y(), -0.1, 1e-10)
        << solver.class_name << " " << solver.attributes.front().second.text();
  }
}

TEST_F(SofaAttributesTest, AttributesOnlyAtSofasDefaultAreAcceptedThereAndRefusedElsewhere) {
  auto scene = loadText(R"(<Node name="root">
  <EulerImplicitSolver impulseBased="false"/><CGLinearSolver/>
  <MechanicalObject position="0 0 0  1 0 0"/>
  <UniformMass totalMass="1" rayleighMass="0.0" separateGravity="0"/>
  <StiffSpringForceField spring="0 1 10 0 1" rayleighStiffness="0"/>
</Node>)");
  int accepted = 0;
  for (const auto& d : seen())
    if (d.message.find("accepted at SOFA's default") != std::string::npos) ++accepted;
  EXPECT_EQ(accepted, 4);
  EXPECT_EQ(loadError(R"(<Node name="root">
  <MechanicalObject position="0 0 0"/>
  <UniformMass rayleighMass="0.1"/>
</Node>)"),
            "bad.scn:3: error: UniformMass 'uniformMass': attribute 'rayleighMass': SOFA's "
            "rayleighMass=\"0.1\" is not implemented here, only its default \"0\" (give Rayleigh "
            "damping on the EulerImplicitSolver)\n");
  // A feature of SOFA's not implemented here says so, rather than "unknown attribute".
  EXPECT_NE(loadError(R"(<Node name="root">
  <MechanicalObject position="0 0 0  1 0 0"/>
  <UniformMass indices="1"/>
</Node>)")
                .find("attribute 'indices': SOFA's indices=\"1\" is not implemented here, only its "
                      "default \"\" (the mass is on every node of the state here)"),
            std::string::npos);
}

TEST_F(SofaAttributesTest, ZeroVectorsAsSofasSavedScenesWriteThem) {
  // SOFA saves "0 0 0" for the velocity and the external force of every object, whatever its
  // size, and its working vectors (force, derivX) too.
  auto scene = loadText(R"(<Node name="root">
  <MechanicalObject name="m" position="0 0 0  1 0 0  2 0 0" velocity="0 0 0" force="0 0 0"
                    externalForce="0 0 0" derivX="0 0 0" restScale="1"/>
  <UniformMass mass="0.1"/>
</Node>)");
  EXPECT_EQ(state(*scene, "/m").v(), std::vector<Vec3>(3, Vec3::Zero()));
  EXPECT_NE(loadError(R"(<Node name="root">
  <MechanicalObject position="0 0 0  1 0 0" velocity="1 0 0"/>
</Node>)")
                .find("expected 2 velocities (one per position), got 1"),
            std::string::npos)
      << "a velocity that is not zero still needs one per position";
}

TEST_F(SofaAttributesTest, SofasOtherNamesOfFields) {
  // MeshSpringForceField's tetrasStiffness/tetrasDamping (older), ComplementaryROI's
  // setIndices1.. (newer than setS1..).
  auto scene = loadText(R"(<Node name="root">
  <MeshTopology position="0 0 0  1 0 0  0 1 0  0 0 1" tetrahedra="0 1 2 3"/>
  <MechanicalObject name="m"/>
  <MeshSpringForceField name="springs" tetrasStiffness="20" tetrasDamping="1"/>
  <ComplementaryROI name="rest" nbSet="1" setIndices1="0 2"/>
</Node>)");
  EXPECT_EQ(scene->root().findComponent("springs")->findField("tetrahedraStiffness")->print(),
            "20");
  EXPECT_EQ(scene->root().findComponent("rest")->findField("indices")->print(), "1 3");
  // SOFA's newest name of EulerImplicitSolver.
  auto newer = loadText(R"(<Node name="root"><EulerImplicitIntegrationScheme name="ode"/>
  <CGLinearSolver/><MechanicalObject position="0 0 0"/><UniformMass/></Node>)");
  EXPECT_NE(dynamic_cast<components::EulerImplicitSolver*>(newer->root().findComponent("ode")),
            nullptr);
}

TEST_F(SofaAttributesTest, AMappingOntoAVisualModelIsLeftOutWithIt) {
  // SOFA's usual visual child: an OglModel carried by a mapping (named, or the node's only
  // model). Headless, both go; the simulation is the same.
  auto scene = loadText(R"(<Node name="root" gravity="0 -10 0">
  <EulerImplicitSolver/><CGLinearSolver iterations="50" tolerance="1e-12" threshold="1e-20"/>
  <MeshTopology name="topo" position="0 0 0  1 0 0  0 1 0  0 0 1" tetrahedra="0 1 2 3"/>
  <MechanicalObject name="dofs"/>
  <UniformMass totalMass="1"/>
  <FixedConstraint indices="0 1 2"/>
  <TetrahedronFEMForceField youngModulus="100" poissonRatio="0.3"/>
  <Node name="named"><OglModel name="Visual" color="red"/>
    <BarycentricMapping input="@.." output="@Visual"/></Node>
  <Node name="implicit"><OglModel color="red"/><IdentityMapping/></Node>
  <Node name="kept"><MechanicalObject name="points" position="0.1 0.1 0.1"/><OglModel/>
    <BarycentricMapping name="map" output="@points"/></Node>
</Node>)");
  EXPECT_NE(scene->root().findComponent("kept/map"), nullptr)
      << "a mapping onto a mechanical object stays, whatever else its node holds";
  int left_out = 0;
  for (const auto& d : seen())
    if (d.message.find("it maps onto the visual model") != std::string::npos) ++left_out;
  EXPECT_EQ(left_out, 2);
  EXPECT_TRUE(scene->root().findNode("named")->components().empty());
  scene->step(2);
  EXPECT_LT(state(*scene, "/dofs").x()[3].y(), 0.0);
}

TEST_F(SofaAttributesTest, InteractionSpringsBetweenObjectsOfChildNodes) {
  // SOFA's pendulum tutorial: the spring at the root names the child nodes (their mechanical
  // objects); the objects are initialised after the spring.
  auto scene = loadText(R"(<Node name="root" gravity="0 0 -9.81" dt="0.01">
  <EulerImplicitSolver/><CGLinearSolver iterations="50" tolerance="1e-12" threshold="1e-20"/>
  <Node name="First"><MechanicalObject name="p" position="0 0 0  1 0 0"/><UniformMass/>
    <FixedConstraint indices="0"/></Node>
  <Node name="Second"><MechanicalObject name="p" position="2 0 0"/><UniformMass/></Node>
  <StiffSpringForceField object1="@First" object2="@Second" spring="1 0 10 0.1 1"/>
  <StiffSpringForceField name="old" object1="First" object2="Second" spring="1 0 10 0.1 1"/>
</Node>)");
  expectDiagnostic("is read as the link \"@First\" \\(SOFA's older syntax\\)");
  expectDiagnostic("is read as the link \"@Second\"");
  const double before = state(*scene, "/Second/p").x()[0].z();
  scene->step(5);
  EXPECT_LT(state(*scene, "/Second/p").x()[0].z(), before) << "it falls, held by the springs";
}

TEST_F(SofaAttributesTest, DefaultsAsSofas) {
  // FixedProjectiveConstraint fixes node 0 when no index is given; MeshMatrixMass without a
  // density weighs totalMass (1 kg).
  auto scene = loadText(R"(<Node name="root" gravity="0 -10 0">
  <EulerImplicitSolver/><CGLinearSolver iterations="50" tolerance="1e-12" threshold="1e-20"/>
  <MeshTopology position="0 0 0  1 0 0  0 1 0  0 0 1" tetrahedra="0 1 2 3"/>
  <MechanicalObject name="dofs"/>
  <MeshMatrixMass name="mass"/>
  <FixedConstraint/>
  <TetrahedronFEMForceField youngModulus="100" poissonRatio="0.3"/>
</Node>)");
  scene->step(3);
  EXPECT_EQ(state(*scene, "/dofs").x()[0], Vec3(0, 0, 0)) << "node 0 fixed";
  EXPECT_LT(state(*scene, "/dofs").x()[1].y(), 0.0);
  auto* mass = dynamic_cast<BaseMass*>(scene->root().findComponent("mass"));
  ASSERT_NE(mass, nullptr);
  EXPECT_NEAR(mass->totalMass(), 1.0, 1e-12);

  // RestShapeSpringsForceField pulls with 100 N/m when no stiffness is given: 1 N at 1 cm.
  auto springs = loadText(R"(<Node name="root" gravity="0 0 0">
  <MechanicalObject name="p" position="0.01 0 0" rest_position="0 0 0"/>
  <RestShapeSpringsForceField name="springs" points="0"/>
</Node>)");
  auto& p = state(*springs, "/p");
  auto* field = dynamic_cast<BaseForceField*>(springs->root().findComponent("springs"));
  ASSERT_NE(field, nullptr);
  p.vec(DerivVec::kForce).assign(1, Vec3::Zero());
  field->addForce();
  EXPECT_NEAR(p.vec(DerivVec::kForce)[0].x(), -1.0, 1e-12);

  // BeamFEMForceField's Poisson's ratio: SOFA's 0.45.
  std::string problem;
  auto beam = testing::testFactory().create("BeamFEMForceField", "Rigid3d", "", problem);
  ASSERT_NE(beam, nullptr) << problem;
  EXPECT_EQ(beam->findField("poissonRatio")->print(), "0.45");
}

TEST(SofaDataPathTest, HaystackRunFindsMeshesThroughDataPath) {
  // A scene naming its mesh as SOFA's examples do ("mesh/cube.obj", relative to SOFA's share/).
  const std::string dir = testing::scratchDir("sofa_data_path");
  std::filesystem::create_directories(dir + "/share/mesh");
  std::filesystem::create_directories(dir + "/scenes");
  std::filesystem::copy_file(std::string(HAYSTACK_TEST_DATA_DIR) + "/meshes/cube_surface.obj",
                             dir + "/share/mesh/cube.obj");
  std::ofstream(dir + "/scenes/cube.scn") << R"(<Node name="root">
  <MeshOBJLoader name="loader" filename="mesh/cube.obj"/>
  <MechanicalObject src="@loader"/>
</Node>
)";
  const std::string run = "env -u SOFA_DATA_PATH " + testing::haystackBinary() + " run " + dir +
                          "/scenes/cube.scn --steps 1 -q";
  const auto without = testing::runCommand(run);
  EXPECT_EQ(without.exit_code, 1);
  EXPECT_NE(without.output.find("no SOFA_DATA_PATH or --data-path"), std::string::npos)
      << without.output;
  const auto with = testing::runCommand(run + " --data-path " + dir + "/share");
  EXPECT_EQ(with.exit_code, 0) << with.output;
  const auto from_env = testing::runCommand("env SOFA_DATA_PATH=/nowhere:" + dir + "/share " +
                                            testing::haystackBinary() + " run " + dir +
                                            "/scenes/cube.scn --steps 1 -q");
  EXPECT_EQ(from_env.exit_code, 0) << from_env.output;
}

}  // namespace
}  // namespace haystack
