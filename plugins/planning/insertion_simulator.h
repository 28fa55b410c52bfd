#pragma once

#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "framework/factory.h"
#include "framework/scene_loader.h"
#include "framework/thread_pool.h"
#include "plugins/planning/candidate_evaluator.h"

namespace haystack::planning {

struct SimulatorOptions {
  /// The most time steps of one insertion; 0: twice the steps the controller needs to push the
  /// needle to its depth, plus 100. An insertion still going then is a failure ("did not stop").
  int max_steps = 0;
  /// m: a needle tip farther than this beyond where the straight needle would be, or not finite,
  /// is a diverged simulation (a failure).
  double divergence = 0.05;
};

/// The geometry of a whole scene at one moment, for exports: every mechanical object whose node
/// has a topology (surfaces, the boundary of volume meshes, the needle's line).
struct ModelSnapshot {
  struct Object {
    std::string path;                 // the mechanical object's, e.g. "/Liver/dofs"
    std::vector<Vec3> points;         // (n x 3), m, world frame
    std::vector<Triangle> triangles;  // a surface, or a volume mesh's boundary
    std::vector<Edge> edges;          // a line (the needle), when there are no triangles
  };
  std::vector<Object> objects;
};

/// The simulation behind the deformable planners (docs/planning.md): runs candidate insertions on
/// instances of one scene description that holds a PlanningProblem. Instances are made once (at
/// most one per thread of the pool, the first in the constructor) and reused: for a candidate,
/// an instance is reset to its initial state, the needle's guide gets the entry point and the
/// angles, the controller its depth, the wall's free region its centre, and only what those
/// edits touch is re-initialised (Scene::reinit(edited)); then it is stepped until the
/// controller stops. Candidates of one evaluate() call run as tasks on the pool, and the steps'
/// own parallel work goes to the same pool, so N candidates at once never use more than the
/// pool's threads. A candidate's result does not depend on the instance or the thread it ran
/// on.
class InsertionSimulator : public CandidateEvaluator {
 public:
  /// Makes the first instance. Throws InputError (SceneError) when the scene does not load or has
  /// no PlanningProblem.
  InsertionSimulator(SceneDescription description, const Factory& factory,
                     std::shared_ptr<ThreadPool> pool, SimulatorOptions options = {});
  ~InsertionSimulator() override;

  const std::string& sceneFile() const { return description_.file; }
  /// The problem as the scene states it (its PlanningProblem at init): the static anatomy G_S
  /// and the parameters.
  const PlanningGeometry& staticGeometry() const { return static_geometry_; }
  const PlanningParameters& parameters() const { return parameters_; }
  /// The scene's axes in the patient (PlanningProblem::patientAxes()) and the rotation from the
  /// scene's frame to LPS.
  const std::string& patientAxes() const { return patient_axes_; }
  const Mat3& sceneToLps() const { return scene_to_lps_; }
  /// The insertion the scene is written with: its guide's entry point and angles, and the depth
  /// its controller pushes the tip past the entry point.
  const InsertionSettings& sceneSettings() const { return scene_settings_; }
  /// The whole model before any insertion.
  const ModelSnapshot& staticModel() const { return static_model_; }

  /// How evaluate() turns a simulated insertion into an Evaluation (the planner gives
  /// evaluateDeformed on its static environment). Must be set before evaluate().
  void setEvaluation(std::function<Evaluation(const SimulatedInsertion&)> evaluation) {
    evaluation_ = std::move(evaluation);
  }
  std::vector<Evaluation> evaluate(const std::vector<InsertionSettings>& candidates) override;
  int concurrency() const override { return pool_->size(); }

  /// One insertion on a free instance (made when none is free, at most one per pool thread). A
  /// candidate that cannot be set (outside the guide's limits), a step that fails and a
  /// diverging simulation come back with `failure` set; they never throw. With `final_model`,
  /// also the whole model at the end.
  SimulatedInsertion simulate(const InsertionSettings& settings,
                              ModelSnapshot* final_model = nullptr);

  /// What the simulations cost so far, s (wall time, summed over threads).
  struct Costs {
    int instances = 0;
    double instance_seconds = 0;  // making the instances (loading, init)
    int simulations = 0;
    double setup_seconds = 0;       // resetting and editing the instances for the candidates
    double simulation_seconds = 0;  // stepping them
    long steps = 0;
  };
  Costs costs() const;

 private:
  struct Instance;
  std::unique_ptr<Instance> makeInstance();
  Instance& acquire();
  void release(Instance& instance);

  SceneDescription description_;
  const Factory& factory_;
  std::shared_ptr<ThreadPool> pool_;
  std::shared_ptr<ResourceCache> resources_;
  SimulatorOptions options_;
  PlanningGeometry static_geometry_;
  PlanningParameters parameters_;
  std::string patient_axes_;
  Mat3 scene_to_lps_ = Mat3::Identity();
  InsertionSettings scene_settings_;
  ModelSnapshot static_model_;
  std::function<Evaluation(const SimulatedInsertion&)> evaluation_;

  mutable std::mutex mutex_;
  std::condition_variable released_;
  std::vector<std::unique_ptr<Instance>> instances_;
  std::vector<Instance*> free_;
  int making_ = 0;  // instances being made
  Costs costs_;
};

/// The whole model of a scene as it is now.
ModelSnapshot snapshotModel(Node& root);

}  // namespace haystack::planning
