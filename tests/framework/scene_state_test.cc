// A scene's state saved and restored (Scene::saveState/restoreState, Component::saveState): a
// restore at step k of a needle insertion (constraints, a corotational tissue, direct and
// preconditioned iterative solvers) then k..n steps gives the bits of the run that saved it; a
// state moves between instances of one description; reset() is a fresh instance, with the
// symbolic analyses kept; a state of another scene is refused.

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "components/constraint/needle_insertion_constraint.h"
#include "components/controller/needle_insertion_controller.h"
#include "components/linearsolver/sparse_ldl_solver.h"
#include "framework/base_mechanical_state.h"
#include "framework/scene_loader.h"
#include "tests/spring_scenes.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

using components::InsertionStatus;
using components::NeedleInsertionConstraint;
using components::NeedleInsertionController;
using components::SparseLDLSolver;

/// Everything a step can change that a caller sees, as raw bits: every state's positions and
/// velocities, the controller's depth, status and target flag, each insertion constraint's
/// flags, forces and points, the time.
class Bits {
 public:
  void add(double v) { bits_.push_back(std::bit_cast<std::uint64_t>(v)); }
  void add(std::uint64_t v) { bits_.push_back(v); }
  void add(const Vec3& v) {
    for (int i = 0; i < 3; ++i) add(v[i]);
  }
  const std::vector<std::uint64_t>& bits() const { return bits_; }

 private:
  std::vector<std::uint64_t> bits_;
};

std::vector<std::uint64_t> snapshot(Scene& scene) {
  Bits out;
  scene.root().forEachComponent([&](Component& c) {
    if (auto* s = dynamic_cast<Vec3State*>(&c)) {
      for (const auto& x : s->x()) out.add(x);
      for (const auto& v : s->v()) out.add(v);
    } else if (auto* r = dynamic_cast<Rigid3State*>(&c)) {
      for (const auto& x : r->x()) {
        out.add(x.center);
        for (int i = 0; i < 4; ++i) out.add(x.orientation.coeffs()[i]);
      }
      for (const auto& v : r->v())
        for (int i = 0; i < 6; ++i) out.add(v[i]);
    } else if (auto* controller = dynamic_cast<NeedleInsertionController*>(&c)) {
      out.add(controller->depth());
      out.add(static_cast<std::uint64_t>(controller->status()));
      out.add(static_cast<std::uint64_t>(controller->enteredTarget()));
    } else if (auto* insertion = dynamic_cast<NeedleInsertionConstraint*>(&c)) {
      out.add(static_cast<std::uint64_t>(insertion->punctured()));
      out.add(static_cast<std::uint64_t>(insertion->tipOutside()));
      out.add(static_cast<std::uint64_t>(insertion->inContact()));
      out.add(insertion->contactForce());
      out.add(insertion->cuttingResistance());
      out.add(insertion->needleForce());
      out.add(static_cast<std::uint64_t>(insertion->tipPoint().tetrahedron));
      for (double w : insertion->tipPoint().weights) out.add(w);
      for (const auto& p : insertion->shaftPoints()) {
        out.add(static_cast<std::uint64_t>(p.tissue.tetrahedron));
        for (double w : p.tissue.weights) out.add(w);
        out.add(p.sigma);
        out.add(p.lambda);
      }
      for (const auto& rows : insertion->lastRows()) out.add(static_cast<std::uint64_t>(rows.rows));
    }
  });
  out.add(scene.time());
  return out.bits();
}

using Trajectory = std::vector<std::vector<std::uint64_t>>;

/// Where two trajectories first differ ("" when equal), instead of printing them whole.
std::string firstDifference(const Trajectory& a, const Trajectory& b) {
  if (a.size() != b.size())
    return std::to_string(a.size()) + " steps against " + std::to_string(b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].size() != b[i].size())
      return "step " + std::to_string(i) + ": " + std::to_string(a[i].size()) + " values against " +
             std::to_string(b[i].size());
    for (std::size_t j = 0; j < a[i].size(); ++j)
      if (a[i][j] != b[i][j])
        return "step " + std::to_string(i) + ", value " + std::to_string(j) + ": " +
               std::to_string(std::bit_cast<double>(a[i][j])) + " against " +
               std::to_string(std::bit_cast<double>(b[i][j]));
  }
  return "";
}

/// The snapshots after each of `steps` steps.
Trajectory run(Scene& scene, int steps) {
  Trajectory states;
  for (int i = 0; i < steps; ++i) {
    scene.step();
    states.push_back(snapshot(scene));
  }
  return states;
}

/// The shipped block insertion (needle, tissue, puncture, cutting, friction; SparseLDLSolver on
/// both objects), with corotational tissue elements (method large).
std::string corotationalBlockScene() {
  std::string xml =
      testing::readFile(std::string(HAYSTACK_SCENES_DIR) + "/examples/needle_insertion_block.scn");
  const std::string small = "method=\"small\"";
  const std::size_t at = xml.find(small);
  EXPECT_NE(at, std::string::npos);
  if (at != std::string::npos) xml.replace(at, small.size(), "method=\"large\"");
  return xml;
}

SceneDescription blockDescription() {
  // The label places the scene beside the shipped one: its mesh path is relative.
  return parseSceneText(corotationalBlockScene(),
                        std::string(HAYSTACK_SCENES_DIR) + "/examples/block_large.scn");
}

/// The wall and liver insertion: PCG solvers preconditioned by a factorisation kept for the whole
/// run (update_step 1e6), the liver's warped, a corotational liver, two insertion constraints and
/// a target.
SceneDescription wallLiverDescription() {
  return parseSceneFile(std::string(HAYSTACK_SCENES_DIR) + "/insertion/needle_wall_liver.scn");
}

class SceneStateTest : public testing::DiagnosticsTest {
 protected:
  std::unique_ptr<Scene> instance(const SceneDescription& description) {
    if (!expecting_) {
      // Gauss-Seidel stops unconverged on a few steps of these insertions (nearly redundant
      // lateral rows): reported once per run.
      expectDiagnostic("Gauss-Seidel stopped unconverged");
      expecting_ = true;
    }
    SceneOptions options;
    options.resources = resources_;
    return instantiateScene(description, testing::testFactory(), options);
  }
  std::shared_ptr<ResourceCache> resources_ = std::make_shared<ResourceCache>();
  bool expecting_ = false;
};

TEST_F(SceneStateTest, RestoringAtStepKGivesTheSameStepsToTheBit) {
  // Block: saved in contact, before the puncture, and again once cutting with shaft points.
  // Wall and liver: saved through the wall, before the liver.
  struct Case {
    const char* name;
    SceneDescription description;
    int k, n;
  };
  const Case cases[] = {{"block, in contact", blockDescription(), 8, 30},
                        {"block, cutting", blockDescription(), 40, 55},
                        {"wall and liver", wallLiverDescription(), 90, 110}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    auto scene = instance(c.description);
    scene->step(c.k);
    const auto at_k = snapshot(*scene);
    const SceneState saved = scene->saveState();
    const Trajectory first = run(*scene, c.n - c.k);
    ASSERT_FALSE(first.back() == at_k) << "the scene moves between k and n";
    scene->restoreState(saved);
    EXPECT_EQ(firstDifference({snapshot(*scene)}, {at_k}), "") << "restored";
    const Trajectory second = run(*scene, c.n - c.k);
    EXPECT_EQ(firstDifference(second, first), "") << "bit-identical steps from the restored state";
    // Twice from one state: restoring only reads it.
    scene->restoreState(saved);
    EXPECT_EQ(firstDifference(run(*scene, c.n - c.k), first), "");
  }
}

TEST_F(SceneStateTest, TheSavedRunsPassThroughTheInsertionsPhases) {
  // What the cases above save: the block's tip pressing the surface at step 8 and cutting with
  // shaft points at step 40; the wall punctured by step 90, the liver not yet.
  auto block = instance(blockDescription());
  auto& insertion = *block->root().get<NeedleInsertionConstraint>(Search::kDown);
  block->step(8);
  EXPECT_TRUE(insertion.inContact());
  EXPECT_FALSE(insertion.punctured());
  block->step(32);
  EXPECT_TRUE(insertion.punctured());
  EXPECT_GE(insertion.shaftPoints().size(), 2u);
  auto wall_liver = instance(wallLiverDescription());
  wall_liver->step(90);
  auto* wall =
      dynamic_cast<NeedleInsertionConstraint*>(wall_liver->root().findComponent("wallInsertion"));
  auto* liver =
      dynamic_cast<NeedleInsertionConstraint*>(wall_liver->root().findComponent("liverInsertion"));
  ASSERT_TRUE(wall && liver);
  EXPECT_TRUE(wall->punctured());
  EXPECT_FALSE(liver->punctured());
  EXPECT_EQ(wall_liver->component<NeedleInsertionController>("/Needle/controller").status(),
            InsertionStatus::kInserting);
}

TEST_F(SceneStateTest, AStateMovesToAnotherInstance) {
  for (const SceneDescription& description : {blockDescription(), wallLiverDescription()}) {
    auto a = instance(description);
    auto b = instance(description);
    a->step(45);
    const SceneState saved = a->saveState();
    b->restoreState(saved);
    EXPECT_EQ(firstDifference({snapshot(*b)}, {snapshot(*a)}), "");
    const Trajectory from_a = run(*a, 15);
    const Trajectory from_b = run(*b, 15);
    EXPECT_EQ(firstDifference(from_b, from_a), "") << "B's steps are A's, bit for bit";
    // B factorised with the analyses the state brought: it analysed nothing itself.
    b->root().forEachComponent([&](Component& c) {
      if (auto* ldl = dynamic_cast<SparseLDLSolver*>(&c)) {
        EXPECT_EQ(ldl->analysisCount(), 0) << ldl->path();
        EXPECT_TRUE(ldl->hasFactor()) << ldl->path();
      }
    });
  }
}

TEST_F(SceneStateTest, OneStateRestoredOnTwoThreadsAtOnce) {
  const SceneDescription description = blockDescription();
  auto reference = instance(description);
  reference->step(35);
  const SceneState saved = reference->saveState();
  const Trajectory expected = run(*reference, 10);
  auto a = instance(description);
  auto b = instance(description);
  Trajectory ta, tb;
  std::thread thread_a([&] {
    a->restoreState(saved);
    ta = run(*a, 10);
  });
  std::thread thread_b([&] {
    b->restoreState(saved);
    tb = run(*b, 10);
  });
  thread_a.join();
  thread_b.join();
  EXPECT_EQ(firstDifference(ta, expected), "");
  EXPECT_EQ(firstDifference(tb, expected), "");
}

TEST_F(SceneStateTest, ResetIsAFreshInstanceAndKeepsTheSymbolicAnalyses) {
  for (const SceneDescription& description : {blockDescription(), wallLiverDescription()}) {
    auto fresh = instance(description);
    const auto initial = snapshot(*fresh);
    const Trajectory expected = run(*fresh, 50);
    auto scene = instance(description);
    run(*scene, 50);
    scene->reset();
    EXPECT_EQ(firstDifference({snapshot(*scene)}, {initial}), "");
    EXPECT_EQ(scene->time(), 0.0);
    EXPECT_EQ(firstDifference(run(*scene, 50), expected), "")
        << "reset then 50 steps: a fresh instance's bits";
    // The solvers re-used their analyses: the initial state has no factor, and a new one is
    // made from the kept symbolic analysis (the same ordering, so the same bits, as above).
    scene->root().forEachComponent([&](Component& c) {
      if (auto* ldl = dynamic_cast<SparseLDLSolver*>(&c)) {
        EXPECT_EQ(ldl->analysisCount(), 1) << ldl->path();
        auto* twin = dynamic_cast<SparseLDLSolver*>(fresh->root().findComponent(ldl->path()));
        ASSERT_NE(twin, nullptr);
        EXPECT_EQ(ldl->factorizationCount(), twin->factorizationCount()) << ldl->path();
      }
    });
  }
}

TEST_F(SceneStateTest, SavingDoesNotChangeTheRun) {
  // A state saved at every step shares the factors: each later factorisation then goes into a
  // new factor instead of the one in use. The bits are those of a run that never saved.
  const SceneDescription description = blockDescription();
  auto plain = instance(description);
  auto saving = instance(description);
  std::vector<SceneState> kept;
  Trajectory with_saves;
  for (int i = 0; i < 40; ++i) {
    kept.push_back(saving->saveState());
    saving->step();
    with_saves.push_back(snapshot(*saving));
  }
  EXPECT_EQ(firstDifference(with_saves, run(*plain, 40)), "");
}

TEST_F(SceneStateTest, WriteStateFileIsTheRestoredRuns) {
  const std::string dir = testing::scratchDir("scene_state_write");
  const std::string file = dir + "/out.txt";
  SceneGraphBuilder xml;
  xml.root().set("dt", 0.1).set("gravity", Vec3(0, -9.81, 0));
  xml.root().add("EulerImplicitSolver");
  xml.root().add("SparseLDLSolver");
  xml.root()
      .add("MechanicalObject", "dofs")
      .set({
          {"position", std::vector<Vec3>{Vec3(0, 0, 0), Vec3(1, 0, 0)}},  // m
          {"velocity", std::vector<Vec3>{Vec3(0, 1, 0), Vec3(1, 0, 0)}},  // m/s
      });
  xml.root().add("UniformMass").set("totalMass", 1.0);  // kg
  xml.root().add("WriteState").set({{"filename", file}, {"writeV", true}});
  auto scene = load(xml);
  scene->step(4);
  const std::string at_4 = testing::readFile(file);
  const SceneState saved = scene->saveState();
  scene->step(5);
  const std::string at_9 = testing::readFile(file);
  ASSERT_GT(at_9.size(), at_4.size());
  scene->restoreState(saved);
  EXPECT_EQ(testing::readFile(file), at_4) << "cut back to what the run had written at step 4";
  scene->step(5);
  EXPECT_EQ(testing::readFile(file), at_9) << "the same lines again, once";
  scene->reset();
  EXPECT_EQ(testing::readFile(file), "") << "reset: the file starts again";
}

TEST(SceneStateDeathTest, AStateOfAnotherSceneIsRefused) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  auto block = [](int n) {
    return instantiateScene(
        testing::springBlockScene(n, testing::kDirectSolver.add).description("block.scn"),
        testing::testFactory());
  };
  auto three = block(3);
  three->step(2);
  const SceneState from_three = three->saveState();
  // Another layout: other components at other paths.
  auto other =
      instantiateScene(parseSceneText("<Node name=\"root\"><EulerImplicitSolver/><CGLinearSolver/>"
                                      "<MechanicalObject name=\"points\" position=\"0 0 0\"/>"
                                      "<UniformMass totalMass=\"1\"/></Node>",
                                      "other.scn"),
                       testing::testFactory());
  EXPECT_DEATH(other->restoreState(from_three), "restoring a state saved from another scene");
  // The same paths, other sizes (a 4 x 4 x 4 block).
  auto four = block(4);
  EXPECT_DEATH(four->restoreState(from_three), "a state of another scene");
  // Its own state is taken.
  three->restoreState(from_three);
  EXPECT_EQ(three->time(), from_three.time);
}

}  // namespace
}  // namespace haystack
