// The simulation the planner exists for, on a shipped dataset: DS1's default straight insertion
// with the scene's forces (scenes/insertion/README.md) moves the tumour by a centimetre, no
// tissue element inverts or loses half its volume, every constraint solve converges, and halving
// the time step moves the tip's end by less than 0.5 mm; and DS8's, whose tip presses and slides
// on the liver's capsule before the puncture, agrees at dt/2 too.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "components/constraintsolver/generic_constraint_solver.h"
#include "components/controller/needle_insertion_controller.h"
#include "components/topology/topology_algorithms.h"
#include "components/topology/topology_container.h"
#include "framework/base_mechanical_state.h"
#include "framework/scene_loader.h"
#include "tests/test_support.h"

namespace haystack {
namespace {

using components::GenericConstraintSolver;
using components::InsertionStatus;
using components::NeedleInsertionController;
using components::TopologyContainer;

struct Outcome {
  int steps = 0;
  InsertionStatus status = InsertionStatus::kInserting;
  Vec3 tip = Vec3::Zero();
  double target_motion = 0;                // m
  double least_liver = 1, least_wall = 1;  // least V / V0 of an element over the run
  long unconverged = 0;
  int most_sweeps = 0;
};

Vec3 centroid(const std::vector<Vec3>& points) {
  Vec3 c = Vec3::Zero();
  for (const Vec3& p : points) c += p;
  return c / static_cast<double>(points.size());
}

/// The least volume ratio of the tissue's tetrahedra now.
double leastVolumeRatio(const Vec3State& state, const TopologyContainer& topology) {
  double least = 1;
  const auto& x = state.x();
  const auto& x0 = state.x0();
  for (const auto& t : topology.tetrahedra())
    least = std::min(least, components::signedVolume(x[t[0]], x[t[1]], x[t[2]], x[t[3]]) /
                                components::signedVolume(x0[t[0]], x0[t[1]], x0[t[2]], x0[t[3]]));
  return least;
}

Outcome insert(const std::string& dataset, double dt) {
  auto scene =
      loadScene(std::string(HAYSTACK_SCENES_DIR) + "/datasets/" + dataset + "/" + dataset + ".scn",
                testing::testFactory());
  if (dt > 0) static_cast<Data<double>*>(scene->root().findField("dt"))->setValue(dt);
  auto& controller = *scene->root().get<NeedleInsertionController>(Search::kDown);
  auto& solver = *scene->root().get<GenericConstraintSolver>(Search::kDown);
  auto* frames = dynamic_cast<Rigid3State*>(scene->root().findComponent("/Needle/frames"));
  auto* tumour = dynamic_cast<Vec3State*>(scene->root().findComponent("/Liver/Tumour/surface"));
  auto* liver = dynamic_cast<Vec3State*>(scene->root().findComponent("/Liver/dofs"));
  auto* wall = dynamic_cast<Vec3State*>(scene->root().findComponent("/AbdominalWall/dofs"));
  auto* liver_topology =
      dynamic_cast<TopologyContainer*>(scene->root().findComponent("/Liver/topology"));
  auto* wall_topology =
      dynamic_cast<TopologyContainer*>(scene->root().findComponent("/AbdominalWall/topology"));
  Outcome out;
  if (!frames || !tumour || !liver || !wall || !liver_topology || !wall_topology) {
    ADD_FAILURE() << dataset << ".scn lacks one of the objects the test follows";
    return out;
  }
  const Vec3 start = centroid(tumour->x());
  while (controller.status() == InsertionStatus::kInserting && out.steps < 2000) {
    scene->step();
    ++out.steps;
    out.most_sweeps = std::max(out.most_sweeps, solver.lastResult().iterations);
    out.least_liver = std::min(out.least_liver, leastVolumeRatio(*liver, *liver_topology));
    out.least_wall = std::min(out.least_wall, leastVolumeRatio(*wall, *wall_topology));
  }
  out.status = controller.status();
  out.tip = frames->x().back().center;
  out.target_motion = (centroid(tumour->x()) - start).norm();
  out.unconverged = solver.unconvergedSteps();
  return out;
}

class DatasetInsertionTest : public testing::DiagnosticsTest {};

TEST_F(DatasetInsertionTest, DeformsMuchKeepsElementsConvergesAndAgreesAtHalfTheTimeStep) {
  const Outcome run = insert("DS1", 0);
  const Outcome half = insert("DS1", 0.005);
  for (const Outcome* o : {&run, &half})
    std::printf(
        "  %d steps: tumour moved %.2f mm; tip (%.2f, %.2f, %.2f) mm; least element volume: "
        "liver %.0f%%, wall %.0f%%; at most %d sweeps, %ld unconverged\n",
        o->steps, 1e3 * o->target_motion, 1e3 * o->tip.x(), 1e3 * o->tip.y(), 1e3 * o->tip.z(),
        100 * o->least_liver, 100 * o->least_wall, o->most_sweeps, o->unconverged);
  for (const Outcome* o : {&run, &half}) {
    EXPECT_EQ(o->status, InsertionStatus::kLeftTarget) << "the needle went through the tumour";
    EXPECT_EQ(o->unconverged, 0) << "every constraint solve converged";
    EXPECT_GT(o->least_liver, 0.5) << "no liver element lost half its volume";
    EXPECT_GT(o->least_wall, 0.5) << "no wall element lost half its volume";
    EXPECT_GT(o->target_motion, 5e-3) << "the tumour moved by more than 5 mm";
  }
  EXPECT_LT((half.tip - run.tip).norm(), 0.5e-3) << "the tip ends within 0.5 mm at dt/2";
  EXPECT_NEAR(half.target_motion, run.target_motion, 1e-3);
}

TEST_F(DatasetInsertionTest, PressingOnTheLiversCapsuleAgreesAtHalfTheTimeStep) {
  // DS8's tip presses and slides on the liver's capsule before it punctures it. While the
  // contact point was searched from the free motion's tip (the needle sprung back towards
  // straight by a share that depends on dt), the two runs' tips ended 0.94 mm apart.
  const Outcome run = insert("DS8", 0);
  const Outcome half = insert("DS8", 0.005);
  std::printf("  tip (%.2f, %.2f, %.2f) mm at dt, (%.2f, %.2f, %.2f) mm at dt/2\n",
              1e3 * run.tip.x(), 1e3 * run.tip.y(), 1e3 * run.tip.z(), 1e3 * half.tip.x(),
              1e3 * half.tip.y(), 1e3 * half.tip.z());
  EXPECT_EQ(half.status, run.status);
  EXPECT_EQ(run.unconverged + half.unconverged, 0);
  EXPECT_LT((half.tip - run.tip).norm(), 0.5e-3) << "the tip ends within 0.5 mm at dt/2";
}

}  // namespace
}  // namespace haystack
