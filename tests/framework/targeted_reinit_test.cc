// Typed field handles, Scene::reinit(edited) (only what an edit touches) and errors of a step:
// the seams a planner uses to run many candidates on one scene instance.

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "components/controller/urdf_needle_guide.h"
#include "framework/base_mechanical_state.h"
#include "framework/scene.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

struct Placement {
  double x = 0.02, y = 0.02;     // m, the entry point on the block's top face (z = 0.04)
  double azimuth = 0, tilt = 0;  // rad
  double centre_x = 0.02;        // m, the free region's centre
};

/// A needle placed by the URDF guide above a 4 cm block of tissue (the block example's mesh),
/// pushed 2 cm in; the block is fixed outside a ball around `centre_x` (as the wall is fixed
/// far from the entry point).
std::string blockScene(const Placement& p) {
  const std::string urdf = std::string(HAYSTACK_SCENES_DIR) + "/needle/needle_guide.urdf";
  const std::string mesh = std::string(HAYSTACK_SCENES_DIR) + "/meshes/block.msh";
  auto n = [](double v) { return std::to_string(v); };
  return R"(<Node name="root" dt="0.01" gravity="0 0 0">
  <FreeMotionAnimationLoop parallelODESolving="true"/>
  <GenericConstraintSolver name="constraintSolver" maxIterations="500" tolerance="1e-9"/>
  <Node name="Tissue">
    <EulerImplicitSolver name="odeSolver" rayleighMass="0.1"/>
    <SparseLDLSolver name="linearSolver"/>
    <MeshGmshLoader name="loader" filename=")" +
         mesh + R"("/>
    <TetrahedronSetTopologyContainer name="topology" src="@loader"/>
    <MechanicalObject name="dofs" template="Vec3d" src="@loader"/>
    <MeshMatrixMass name="mass" massDensity="1000" lumping="true"/>
    <TetrahedronFEMForceField name="FEM" method="svd" youngModulus="5000" poissonRatio="0.45"/>
    <SphereROI name="nearEntry" centers=")" +
         n(p.centre_x) + R"( 0.02 0.04" radii="0.035"/>
    <ComplementaryROI name="farFromEntry" nbSet="1" setS1="@nearEntry.indices"/>
    <FixedConstraint name="fixed" indices="@farFromEntry.indices"/>
    <LinearSolverConstraintCorrection/>
  </Node>
  <Node name="Needle">
    <EulerImplicitSolver name="odeSolver" rayleighMass="1"/>
    <SparseLDLSolver name="linearSolver"/>
    <URDFNeedleGuide name="guide" filename=")" +
         urdf + R"(" nbFrames="11" standoff="0.002"
        jointNames="entry_x entry_y entry_z azimuth tilt"
        jointValues=")" +
         n(p.x) + " " + n(p.y) + " 0.04 " + n(p.azimuth) + " " + n(p.tilt) + R"("/>
    <MechanicalObject name="frames" template="Rigid3d" position="@guide.position"/>
    <MeshTopology name="lines" lines="@guide.edges"/>
    <UniformMass name="mass" totalMass="0.001389" vertexMass="1 1 2.016e-07 0 0 0 2.418e-05 0 0 0 2.418e-05"/>
    <FixedConstraint name="base" indices="0"/>
    <BeamFEMForceField name="beams" radius="@guide.radius" youngModulus="7.5e10" poissonRatio="0.3"/>
    <NeedleInsertionController name="controller" speed="0.04" maxDepth="0.02"/>
    <LinearSolverConstraintCorrection/>
  </Node>
  <NeedleInsertionConstraint name="insertion" needle="@Needle/frames" tissue="@Tissue/dofs"
      punctureForce="0.3" cuttingForce="0.2" frictionForce="0.02" pointSpacing="0.003"/>
</Node>)";
}

std::vector<Vec3> points(Scene& scene, const std::string& path) {
  return dynamic_cast<BaseMechanicalState&>(*scene.root().findComponent(path)).points();
}

class TargetedReinitTest : public testing::DiagnosticsTest {};

TEST_F(TargetedReinitTest, AnEditedAndReinitialisedInstanceRunsAsAFreshOneBitForBit) {
  // The block leaves Gauss-Seidel a few unconverged sweeps (reported once per scene).
  expectDiagnostic("Gauss-Seidel stopped unconverged");
  // The needle's tip turns one small element inside out: svd goes on, reporting it once.
  expectDiagnostic("1 tetrahedron is inverted after the step .*; method svd goes on");
  Placement moved;
  moved.x = 0.017;
  moved.azimuth = 0.6;
  moved.tilt = 0.25;
  moved.centre_x = 0.016;
  auto fresh = loadText(blockScene(moved), "moved.scn");
  fresh->step(60);

  auto reused = loadText(blockScene(Placement{}), "start.scn");
  reused->step(25);  // a run with the old placement first: its state must not leak
  reused->reset();
  auto& guide = reused->component<components::URDFNeedleGuide>("/Needle/guide");
  auto centres = reused->field<std::vector<Vec3>>("/Tissue/nearEntry.centers");
  auto depth = reused->field<double>("/Needle/controller.maxDepth");
  guide.setJointValue("entry_x", moved.x);
  guide.setJointValue("azimuth", moved.azimuth);
  guide.setJointValue("tilt", moved.tilt);
  centres.set({Vec3(moved.centre_x, 0.02, 0.04)});
  depth.set(0.02);
  reused->reinit({&guide, &depth.component(), &centres.component()});
  reused->step(60);

  EXPECT_EQ(points(*reused, "/Needle/frames"), points(*fresh, "/Needle/frames"));
  EXPECT_EQ(points(*reused, "/Tissue/dofs"), points(*fresh, "/Tissue/dofs"));
  EXPECT_NE(points(*reused, "/Tissue/dofs"),
            points(*loadText(blockScene(Placement{}), "start2.scn"), "/Tissue/dofs"))
      << "the tissue moved";
}

TEST_F(TargetedReinitTest, OnlyTheEditedComponentsAndTheirDependentsAreReinitialised) {
  auto scene = loadText(blockScene(Placement{}));
  auto& guide = scene->component<components::URDFNeedleGuide>("/Needle/guide");
  auto centres = scene->field<std::vector<Vec3>>("/Tissue/nearEntry.centers");
  guide.setJointValue("tilt", 0.1);
  centres.set({Vec3(0.018, 0.02, 0.04)});
  const int count = scene->reinit({&guide, &centres.component()});
  std::vector<std::string> paths;
  for (const Component* c : scene->lastReinitialized()) paths.push_back(c->path());
  EXPECT_EQ(count, static_cast<int>(paths.size()));
  auto has = [&](const std::string& p) {
    return std::find(paths.begin(), paths.end(), p) != paths.end();
  };
  // Downstream of the guide: the needle's frames and everything that reads them; of the ROI:
  // the complement and the constraint that fixes it.
  for (const char* p :
       {"/Needle/guide", "/Needle/frames", "/Needle/lines", "/Needle/beams", "/Needle/controller",
        "/insertion", "/Tissue/nearEntry", "/Tissue/farFromEntry", "/Tissue/fixed"})
    EXPECT_TRUE(has(p)) << p;
  // Not touched: the mesh, the tissue's state, its FEM (rest stiffness), its solvers.
  for (const char* p : {"/Tissue/loader", "/Tissue/topology", "/Tissue/dofs", "/Tissue/FEM",
                        "/Tissue/mass", "/Tissue/linearSolver", "/Tissue/odeSolver"})
    EXPECT_FALSE(has(p)) << p;
  // And the edit took effect: the needle now leans.
  const auto frames = points(*scene, "/Needle/frames");
  const Vec3 axis = (frames.back() - frames.front()).normalized();
  EXPECT_NEAR(std::acos(-axis.z()), 0.1, 1e-12);
}

TEST_F(TargetedReinitTest, HandlesNameWhatIsWrong) {
  auto scene = loadText(blockScene(Placement{}), "handles.scn");
  auto error = [&](auto make) {
    try {
      make();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(error([&] { scene->field<double>("/Needle/nope.maxDepth"); }),
            "handles.scn: no component \"/Needle/nope\" (expected a component)");
  EXPECT_EQ(error([&] { scene->field<double>("/Needle/controller.maxDepht"); }),
            "handles.scn: NeedleInsertionController 'controller' has no field 'maxDepht'");
  EXPECT_EQ(error([&] { scene->field<int>("/Needle/controller.maxDepth"); }),
            "handles.scn: NeedleInsertionController 'controller': field 'maxDepth' is of type "
            "number, not integer");
  EXPECT_EQ(error([&] { scene->field<double>("/Needle/controller"); }),
            "handles.scn: \"/Needle/controller\" is not a field's path (expected "
            "\"/Node/component.field\")");
  EXPECT_EQ(error([&] { scene->component<components::URDFNeedleGuide>("/Needle/controller"); }),
            "handles.scn: NeedleInsertionController 'controller' at \"/Needle/controller\" is not "
            "of the expected kind");
}

TEST_F(TargetedReinitTest, AnErrorDuringAStepReachesTheCaller) {
  // A point without mass or stiffness: the implicit system is singular, and the direct solver
  // says so during the step; step() throws with that message.
  expectDiagnostic("CHOLMOD|singular|not positive|factor");
  auto scene = loadText(R"(<Node name="root" dt="0.01">
  <EulerImplicitSolver/>
  <SparseLDLSolver name="ldl"/>
  <MechanicalObject name="p" position="0 0 0"/>
  <ConstantForceField force="1 0 0"/>
</Node>)",
                        "singular.scn");
  try {
    scene->step();
    ADD_FAILURE() << "no error";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("singular.scn"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace haystack
