// The simulation reports its own failures (issue 16): a state that is not finite, a state that
// explodes, inverted tetrahedra, a linear solve and a constraint solve that fail are each
// reported within the step by the component concerned, and Scene::step() throws
// SimulationError; `haystack run` stops with exit status 1; a parameter edited from code to an
// invalid value is refused at reinit, naming the component and the attribute.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <regex>
#include <string>

#include "components/state/mechanical_object.h"
#include "framework/scene.h"
#include "tests/fem_scenes.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

using testing::BoxMesh;

class SimulationFailuresTest : public testing::DiagnosticsTest {
 protected:
  /// Steps `scene` up to `steps` times; returns the text of the SimulationError that stops it
  /// and the step (1-based) it was thrown at; {0, ""} when none is.
  static std::pair<int, std::string> failure(Scene& scene, int steps) {
    for (int k = 1; k <= steps; ++k) {
      try {
        scene.step();
      } catch (const SimulationError& e) {
        return {k, e.what()};
      }
    }
    return {0, ""};
  }
  static testing::NodeContent ldl() { return testing::component("SparseLDLSolver"); }
  /// The soft beam 24 cm long with 1,000 s steps.
  SceneGraphBuilder hugeStep() const {
    return testing::saggingBeamScene(long_, ldl(), {}, {}, /*dt=*/1000);
  }
  BoxMesh mesh_{6, 1, 1, 0.12, 0.02, 0.02};
  BoxMesh long_{12, 1, 1, 0.24, 0.02, 0.02};
};

TEST_F(SimulationFailuresTest, AStateThatIsNotFiniteStopsTheStepNamingTheNode) {
  auto scene = load(testing::saggingBeamScene(mesh_, ldl()));
  scene->step();
  auto& dofs = scene->component<components::Vec3MechanicalObject>("/body/dofs");
  dofs.x()[mesh_.node(6, 1, 1)].x() = std::numeric_limits<double>::quiet_NaN();
  expectDiagnostic(
      "MechanicalObject 'dofs': the state is broken after the step: the position of node [0-9]+ "
      "is not a finite number");
  const auto [step, what] = failure(*scene, 1);
  EXPECT_EQ(step, 1);
  EXPECT_NE(what.find("the step at t = 0.04"), std::string::npos) << what;
  EXPECT_NE(what.find("test.scn:"), std::string::npos) << what;  // the state's line
}

TEST_F(SimulationFailuresTest, AHugeTimeStepIsReportedAtItsFirstStep) {
  // 1,000 s steps of a soft cantilever 24 cm long: the implicit step lands on the linearised
  // sag, metres for this beam, its elements sheared through themselves.
  auto scene = load(hugeStep());
  expectDiagnostic(
      "MechanicalObject 'dofs': the state explodes: in one step node [0-9]+ moved [0-9.e+]+ m "
      "relative to the state's mean motion, more than the state's size of 0.242 m");
  const auto [step, what] = failure(*scene, 3);
  EXPECT_EQ(step, 1) << what;
}

TEST_F(SimulationFailuresTest, InvertedTetrahedraStopTheStep) {
  // A load that crushes the free end's elements within a few 20 ms steps, less than the
  // beam's size: not an explosion, but tetrahedra turned inside out.
  auto scene =
      load(testing::saggingBeamScene(mesh_, ldl(), {}, {}, 0.02, [&](SceneNodeBuilder& body) {
        body.add("ConstantForceField")
            .set("indices", mesh_.face(mesh_.nx))
            .set("totalForce", Vec3(-8, 0, 0));  // N
      }));
  expectDiagnostic(
      "TetrahedronFEMForceField.*[0-9]+ tetrahedr(on is|a are) inverted after the "
      "step \\(turned inside out against the rest shape; first tetrahedron [0-9]+ "
      "at \\(.*\\) m, volume -[0-9.e-]+ m\\^3\\): the loads or the time step are too "
      "large for the mesh");
  const auto [step, what] = failure(*scene, 100);
  EXPECT_GT(step, 0) << "the load should crush the beam";
  EXPECT_NE(what.find("tetrahedra are inverted"), std::string::npos) << what;
}

TEST_F(SimulationFailuresTest, AFactorisationThatFailsStopsTheStep) {
  // Two massless points, nothing else: the system matrix is zero.
  auto scene = loadText(
      "<Node name=\"root\" dt=\"0.01\" gravity=\"0 -9.81 0\"><Node name=\"body\">"
      "<EulerImplicitSolver/><SparseLDLSolver name=\"ldl\"/>"
      "<MechanicalObject name=\"dofs\" position=\"0 0 0  1 0 0\"/>"
      "<UniformMass totalMass=\"0\"/></Node></Node>");
  expectDiagnostic("SparseLDLSolver 'ldl': CHOLMOD could not factorise the 6-row system");
  const auto [step, what] = failure(*scene, 1);
  EXPECT_EQ(step, 1);
  EXPECT_NE(what.find("CHOLMOD could not factorise"), std::string::npos) << what;
}

TEST_F(SimulationFailuresTest, ConstraintsThatContradictEachOtherStopTheStep) {
  // One point held by two constraints at two places 1 cm apart.
  auto scene = loadText(
      "<Node name=\"root\" dt=\"0.01\" gravity=\"0 0 0\"><FreeMotionAnimationLoop/>"
      "<GenericConstraintSolver name=\"gs\" maxIterations=\"100\" tolerance=\"1e-10\"/>"
      "<Node name=\"body\"><EulerImplicitSolver/><SparseLDLSolver/>"
      "<MechanicalObject name=\"dofs\" position=\"0.005 0 0\"/><UniformMass totalMass=\"1\"/>"
      "<LinearSolverConstraintCorrection/></Node>"
      "<Node name=\"a\"><MechanicalObject name=\"p\" position=\"0 0 0\"/>"
      "<UncoupledConstraintCorrection compliance=\"0\"/></Node>"
      "<Node name=\"b\"><MechanicalObject name=\"p\" position=\"0.01 0 0\"/>"
      "<UncoupledConstraintCorrection compliance=\"0\"/></Node>"
      "<BilateralLagrangianConstraint object1=\"@body/dofs\" object2=\"@a/p\" first_point=\"0\" "
      "second_point=\"0\"/>"
      "<BilateralLagrangianConstraint name=\"other\" object1=\"@body/dofs\" object2=\"@b/p\" "
      "first_point=\"0\" second_point=\"0\"/></Node>");
  expectDiagnostic(
      "GenericConstraintSolver 'gs': the constraints cannot hold together: after 100 sweeps they "
      "are "
      "0.01[0-9]* m from holding, no closer than with no constraint force "
      "\\(0.005[0-9]* m\\)");
  const auto [step, what] = failure(*scene, 1);
  EXPECT_EQ(step, 1);
  EXPECT_NE(what.find("constraints that contradict each other"), std::string::npos) << what;
}

TEST_F(SimulationFailuresTest, ANegativeYoungsModulusSetFromCodeIsRefusedAtReinit) {
  auto scene = load(testing::saggingBeamScene(mesh_, ldl(), {}, {{"name", "fem"}}));
  scene->field<std::vector<double>>("/body/fem.youngModulus").set({-30000});
  expectDiagnostic(
      "TetrahedronFEMForceField 'fem': attribute 'youngModulus': expected positive "
      "numbers");
  try {
    scene->reinit();
    FAIL() << "a negative Young's modulus must be refused";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("youngModulus"), std::string::npos) << e.what();
  }
}

TEST_F(SimulationFailuresTest, HaystackRunStopsWithExitStatusOneAndTheMessage) {
  const std::string file = testing::scratchDir("simulation_failures") + "/huge_dt.scn";
  const std::string xml = hugeStep().xml();
  std::ofstream(file) << xml;
  const int state_line = testing::lineOf(xml, "<MechanicalObject");  // the error names it
  const auto r =
      testing::runCommand(testing::haystackBinary() + " run '" + file + "' --steps 5 --quiet");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(file + ":" + std::to_string(state_line) + ": error: "), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("the state explodes"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("haystack run: stopped at step 1 (t = 1000 s) after errors"),
            std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace haystack
