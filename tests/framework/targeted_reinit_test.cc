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
SceneGraphBuilder blockScene(const Placement& p) {
  const std::string urdf = std::string(HAYSTACK_SCENES_DIR) + "/needle/needle_guide.urdf";
  const std::string mesh = std::string(HAYSTACK_SCENES_DIR) + "/meshes/block.msh";
  SceneGraphBuilder scene;
  scene.root().set("dt", 0.01).set("gravity", Vec3(0, 0, 0));
  scene.root().add("FreeMotionAnimationLoop").set("parallelODESolving", true);
  scene.root()
      .add("GenericConstraintSolver", "constraintSolver")
      .set("maxIterations", 500)
      .set("tolerance", 1e-9);

  SceneNodeBuilder& tissue = scene.root().child("Tissue");
  tissue.add("EulerImplicitSolver", "odeSolver").set("rayleighMass", 0.1);
  tissue.add("SparseLDLSolver", "linearSolver");
  tissue.add("MeshGmshLoader", "loader").set("filename", mesh);
  tissue.add("TetrahedronSetTopologyContainer", "topology").set("src", "@loader");
  tissue.add("MechanicalObject", "dofs").set("template", "Vec3d").set("src", "@loader");
  tissue.add("MeshMatrixMass", "mass").set("massDensity", 1000).set("lumping", true);
  tissue.add("TetrahedronFEMForceField", "FEM")
      .set("method", "svd")
      .set("youngModulus", 5000)
      .set("poissonRatio", 0.45);
  tissue.add("SphereROI", "nearEntry")
      .set("centers", Vec3(p.centre_x, 0.02, 0.04))
      .set("radii", 0.035);
  tissue.add("ComplementaryROI", "farFromEntry").set("nbSet", 1).set("setS1", "@nearEntry.indices");
  tissue.add("FixedConstraint", "fixed").set("indices", "@farFromEntry.indices");
  tissue.add("LinearSolverConstraintCorrection");

  SceneNodeBuilder& needle = scene.root().child("Needle");
  needle.add("EulerImplicitSolver", "odeSolver").set("rayleighMass", 1);
  needle.add("SparseLDLSolver", "linearSolver");
  needle.add("URDFNeedleGuide", "guide")
      .set("filename", urdf)
      .set("nbFrames", 11)
      .set("standoff", 0.002)
      .set("jointNames", "entry_x entry_y entry_z azimuth tilt")
      .set("jointValues", std::vector<double>{p.x, p.y, 0.04, p.azimuth, p.tilt});
  needle.add("MechanicalObject", "frames")
      .set("template", "Rigid3d")
      .set("position", "@guide.position");
  needle.add("MeshTopology", "lines").set("lines", "@guide.edges");
  // SOFA's rigid mass: the mass (kg), the volume, the inertia matrix per unit mass (row by row).
  needle.add("UniformMass", "mass")
      .set("totalMass", 0.001389)
      .set("vertexMass",
           std::vector<double>{1, 1, 2.016e-07, 0, 0, 0, 2.418e-05, 0, 0, 0, 2.418e-05});
  needle.add("FixedConstraint", "base").set("indices", 0);
  needle.add("BeamFEMForceField", "beams")
      .set("radius", "@guide.radius")
      .set("youngModulus", 7.5e10)
      .set("poissonRatio", 0.3);
  needle.add("NeedleInsertionController", "controller").set("speed", 0.04).set("maxDepth", 0.02);
  needle.add("LinearSolverConstraintCorrection");

  scene.root()
      .add("NeedleInsertionConstraint", "insertion")
      .set("needle", "@Needle/frames")
      .set("tissue", "@Tissue/dofs")
      .set("punctureForce", 0.3)
      .set("cuttingForce", 0.2)
      .set("frictionForce", 0.02)
      .set("pointSpacing", 0.003);
  return scene;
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
  auto fresh = load(blockScene(moved), "moved.scn");
  fresh->step(60);

  auto reused = load(blockScene(Placement{}), "start.scn");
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
            points(*load(blockScene(Placement{}), "start2.scn"), "/Tissue/dofs"))
      << "the tissue moved";
}

TEST_F(TargetedReinitTest, OnlyTheEditedComponentsAndTheirDependentsAreReinitialised) {
  auto scene = load(blockScene(Placement{}));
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
  auto scene = load(blockScene(Placement{}), "handles.scn");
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
