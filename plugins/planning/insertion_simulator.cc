#include "plugins/planning/insertion_simulator.h"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "components/topology/topology_container.h"
#include "framework/base_mechanical_state.h"
#include "framework/base_topology.h"
#include "framework/scene.h"
#include "plugins/planning/planning_problem.h"

namespace haystack::planning {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string millimetres(const Vec3& p) {
  char text[96];
  std::snprintf(text, sizeof text, "(%.1f, %.1f, %.1f) mm", 1e3 * p.x(), 1e3 * p.y(), 1e3 * p.z());
  return text;
}

}  // namespace

/// One scene instance with the handles a candidate edits, resolved once.
struct InsertionSimulator::Instance {
  std::unique_ptr<Scene> scene;
  PlanningProblem* problem = nullptr;
  components::URDFNeedleGuide* guide = nullptr;
  components::NeedleInsertionController* controller = nullptr;
  MechanicalState<Rigid3Types>* needle = nullptr;
  FieldHandle<double> max_depth;                // the controller's: m of base travel
  FieldHandle<std::vector<Vec3>> wall_centres;  // the wall's free region, if any
  std::vector<Component*> edited;               // what a candidate edits
  double standoff = 0;                          // m: the tip starts this far before the entry
  double speed = 0;                             // m/s: the controller's
};

ModelSnapshot snapshotModel(Node& root) {
  ModelSnapshot model;
  root.forEachNode([&](Node& node) {
    auto* state = node.get<BaseMechanicalState>();
    const auto* topology = node.get<BaseTopology>();
    if (!state || !topology) return;
    ModelSnapshot::Object object;
    object.path = state->path();
    object.points = state->points();
    const auto* container = dynamic_cast<const components::TopologyContainer*>(topology);
    if (container && !topology->tetrahedra().empty())
      object.triangles = container->boundaryTriangles();
    else
      object.triangles = topology->triangles();
    if (object.triangles.empty()) object.edges = topology->edges();
    model.objects.push_back(std::move(object));
  });
  return model;
}

InsertionSimulator::InsertionSimulator(SceneDescription description, const Factory& factory,
                                       std::shared_ptr<ThreadPool> pool, SimulatorOptions options)
    : description_(std::move(description)),
      factory_(factory),
      pool_(pool ? std::move(pool) : std::make_shared<ThreadPool>(1)),
      resources_(std::make_shared<ResourceCache>()),
      options_(options) {
  const auto start = Clock::now();
  auto first = makeInstance();
  costs_.instances = 1;
  costs_.instance_seconds = secondsSince(start);
  static_geometry_ = first->problem->geometry();
  parameters_ = first->problem->parameters();
  patient_axes_ = first->problem->patientAxes();
  scene_to_lps_ = first->problem->sceneToLps();
  scene_settings_.entry = Vec3(first->guide->jointValue(PlanningProblem::kEntryJoints[0]),
                               first->guide->jointValue(PlanningProblem::kEntryJoints[1]),
                               first->guide->jointValue(PlanningProblem::kEntryJoints[2]));
  scene_settings_.direction =
      directionFromAngles({first->guide->jointValue(PlanningProblem::kAzimuthJoint),
                           first->guide->jointValue(PlanningProblem::kTiltJoint)});
  scene_settings_.depth = first->max_depth.get() - first->standoff;
  static_model_ = snapshotModel(first->scene->root());
  free_.push_back(first.get());
  instances_.push_back(std::move(first));
}

InsertionSimulator::~InsertionSimulator() = default;

std::unique_ptr<InsertionSimulator::Instance> InsertionSimulator::makeInstance() {
  auto instance = std::make_unique<Instance>();
  SceneOptions options;
  options.resources = resources_;
  options.pool = pool_;
  instance->scene = instantiateScene(description_, factory_, options);
  Scene& scene = *instance->scene;
  const auto problems = scene.root().getAll<PlanningProblem>(Search::kDown);
  if (problems.size() != 1)
    throw InputError(description_.file + ": " +
                     (problems.empty() ? std::string("the scene has no PlanningProblem")
                                       : "the scene has " + std::to_string(problems.size()) +
                                             " PlanningProblems") +
                     ": the planner needs exactly one, linking the skin, the target, the "
                     "obstacles, the needle's guide and controller (docs/planning.md)");
  instance->problem = problems.front();
  instance->guide = &instance->problem->guide();
  instance->controller = &instance->problem->controller();
  instance->needle = instance->controller->node()->get<MechanicalState<Rigid3Types>>();
  if (!instance->needle)
    throw InputError(description_.file + ": " + instance->controller->describe() +
                     " has no Rigid3d MechanicalObject (the needle) in its node");
  instance->max_depth = scene.field<double>(instance->controller->path() + ".maxDepth");
  instance->standoff = scene.field<double>(instance->guide->path() + ".standoff").get();
  instance->speed = scene.field<double>(instance->controller->path() + ".speed").get();
  instance->edited = {instance->guide, instance->controller};
  if (auto* wall = instance->problem->wallRegion()) {
    instance->wall_centres = scene.field<std::vector<Vec3>>(wall->path() + ".centers");
    if (instance->wall_centres.get().size() != 1)
      throw InputError(description_.file + ": " + wall->describe() +
                       " (the PlanningProblem's wallRegion) must have one centre, the entry "
                       "point; it has " +
                       std::to_string(instance->wall_centres.get().size()));
    instance->edited.push_back(wall);
  }
  return instance;
}

InsertionSimulator::Instance& InsertionSimulator::acquire() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    if (!free_.empty()) {
      Instance* instance = free_.back();
      free_.pop_back();
      return *instance;
    }
    if (static_cast<int>(instances_.size()) + making_ < pool_->size()) {
      ++making_;
      lock.unlock();
      const auto start = Clock::now();
      std::unique_ptr<Instance> made;
      try {
        made = makeInstance();
      } catch (...) {
        lock.lock();
        --making_;
        throw;
      }
      const double seconds = secondsSince(start);
      lock.lock();
      --making_;
      costs_.instances += 1;
      costs_.instance_seconds += seconds;
      instances_.push_back(std::move(made));
      return *instances_.back();
    }
    released_.wait(lock);
  }
}

void InsertionSimulator::release(Instance& instance) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    free_.push_back(&instance);
  }
  released_.notify_one();
}

SimulatedInsertion InsertionSimulator::simulate(const InsertionSettings& settings,
                                                ModelSnapshot* final_model) {
  Instance& in = acquire();
  struct Release {
    InsertionSimulator* self;
    Instance* instance;
    ~Release() { self->release(*instance); }
  } guard{this, &in};

  SimulatedInsertion r;
  r.settings = settings;
  const auto setup_start = Clock::now();
  Scene& scene = *in.scene;
  scene.diagnostics().clear();
  try {
    scene.reset();
    const DirectionAngles angles = directionAngles(settings.direction);
    for (int k = 0; k < 3; ++k)
      in.guide->setJointValue(PlanningProblem::kEntryJoints[k], settings.entry[k]);
    in.guide->setJointValue(PlanningProblem::kAzimuthJoint, angles.azimuth);
    in.guide->setJointValue(PlanningProblem::kTiltJoint, angles.tilt);
    in.max_depth.set(settings.depth + in.standoff);
    if (in.wall_centres) in.wall_centres.set({settings.entry});
    scene.reinit(in.edited);
  } catch (const InputError& e) {
    r.failure = std::string("the candidate cannot be set up: ") + e.what();
  }
  r.setup_seconds = secondsSince(setup_start);
  const auto run_start = Clock::now();
  if (r.failure.empty()) {
    const double travel = settings.depth + in.standoff;  // m, of the needle's base
    const int max_steps =
        options_.max_steps > 0
            ? options_.max_steps
            : static_cast<int>(std::ceil(2 * travel / (in.speed * scene.dt()))) + 100;
    try {
      while (in.controller->status() == components::InsertionStatus::kInserting) {
        if (r.steps >= max_steps) {
          r.failure = "the insertion did not stop after " + std::to_string(max_steps) + " steps";
          break;
        }
        scene.step();
        ++r.steps;
        const Vec3 tip = in.needle->x().back().center;
        if (!tip.allFinite() || (tip - settings.entry).norm() > travel + options_.divergence) {
          r.failure = "the simulation diverged at step " + std::to_string(r.steps) +
                      " (needle tip at " + (tip.allFinite() ? millimetres(tip) : "NaN") + ")";
          break;
        }
      }
    } catch (const SimulationError& e) {
      r.failure = "the simulation failed at step " + std::to_string(r.steps + 1) + ": " + e.what();
    }
  }
  r.simulation_seconds = secondsSince(run_start);
  r.stop = components::insertionStatusName(in.controller->status());
  if (const auto& hit = in.controller->obstacleHit())
    r.hit_bone = hit->path + " at " + millimetres(hit->point) + ", " +
                 std::to_string(static_cast<int>(std::lround(hit->from_tip * 1e3))) +
                 " mm behind the tip";
  for (const Rigid3& frame : in.needle->x()) r.needle.push_back(frame.center);
  r.deformed = in.problem->geometry();
  if (final_model) *final_model = snapshotModel(scene.root());
  {
    std::lock_guard<std::mutex> lock(mutex_);
    costs_.simulations += 1;
    costs_.setup_seconds += r.setup_seconds;
    costs_.simulation_seconds += r.simulation_seconds;
    costs_.steps += r.steps;
  }
  return r;
}

std::vector<Evaluation> InsertionSimulator::evaluate(
    const std::vector<InsertionSettings>& candidates) {
  if (!evaluation_) throw std::logic_error("InsertionSimulator::evaluate before setEvaluation");
  std::vector<Evaluation> out(candidates.size());
  std::vector<std::function<void()>> tasks;
  for (std::size_t i = 0; i < candidates.size(); ++i)
    tasks.emplace_back([&, i] { out[i] = evaluation_(simulate(candidates[i])); });
  pool_->run(tasks);
  return out;
}

InsertionSimulator::Costs InsertionSimulator::costs() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return costs_;
}

}  // namespace haystack::planning
