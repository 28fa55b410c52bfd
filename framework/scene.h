#pragma once

#include <memory>
#include <string>
#include <vector>

#include "framework/diagnostics.h"
#include "framework/error.h"
#include "framework/field_handle.h"
#include "framework/link.h"
#include "framework/node.h"
#include "framework/resource_cache.h"

namespace haystack {

/// A scene that could not be built or initialised; what() lists every error, one per line,
/// each as `file:line: error: ...`.
class SceneError : public InputError {
 public:
  using InputError::InputError;
};

/// A step that could not be completed: what() lists the errors the components reported during
/// it, one per line (`file:line: error: ...`). The scene's state is then undefined until reset()
/// or restoreState().
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The mutable state of a whole scene (Scene::saveState()): each component's, in scene order,
/// and the time. Made by one instance, it can be restored into it or into another instance of the
/// same scene description, any number of times, and into several scenes on several threads at
/// once (restoring only reads it). Immutable parts (a numeric factorisation) are shared with the
/// scene that saved them rather than copied (see Component).
struct SceneState {
  std::vector<StateArchive> components;  // one per component, scene order
  std::vector<std::string> paths;        // the components' paths, to check the layout
  double time = 0;                       // s
};

/// A scene graph with its diagnostics and lifecycle: one simulation instance.
/// Several Scenes may be made from one SceneDescription and stepped on different threads; they
/// share only the read-only ResourceCache.
class Scene {
 public:
  /// `pool`: threads for the work inside a step (see Node::threadPool()); may be null.
  explicit Scene(std::shared_ptr<ResourceCache> resources = nullptr, std::string scene_file = "",
                 std::shared_ptr<ThreadPool> pool = nullptr);
  ~Scene();
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  Node& root() { return *root_; }
  const Node& root() const { return *root_; }
  Diagnostics& diagnostics() { return diagnostics_; }
  const std::string& file() const { return environment_.scene_file; }
  ResourceCache& resources() { return *environment_.resources; }
  /// Time spent in the phases of the steps so far (see ScopedTiming).
  TimingStats& timing() { return timing_; }

  /// Resolves links, initialises every component (scene order), then lets solvers see the
  /// finished graph. Throws SceneError listing all errors.
  void init();
  bool isInitialized() const { return initialized_; }
  /// One time step of dt() seconds with the root's animation loop. Throws SimulationError when a
  /// component reports an error during the step (a factorisation that failed, a solver that
  /// diverged).
  void step();
  /// Several steps.
  void step(int count);
  /// Back to exactly the state right after init() (or the last reinit()), time included:
  /// restores the snapshot those saved. Caches (symbolic analyses) are kept.
  void reset();
  /// A copy of the mutable state of every component (positions, velocities, constraint points,
  /// factorisations in use, counters) and the time.
  SceneState saveState() const;
  /// Brings back a state saved by this scene or another instance of the same description;
  /// stepping on from it gives the same results to the bit as stepping on from where it was
  /// saved. Aborts when the layouts differ.
  void restoreState(const SceneState& state);

  /// Applies edits of fields made from code: re-reads linked values and re-initialises every
  /// component in scene order (Component::reinit(), by default init() again), then bwdInit().
  /// This restarts the simulation: every state starts again from its fields (a MechanicalObject
  /// from its `position` and `velocity`, a constraint without its points), the time goes back to
  /// the start time, and the state after this call is what reset() returns to. Throws SceneError
  /// on errors (e.g. an edited value out of range).
  void reinit();
  /// The same for edits of the fields of `edited` only: re-initialises them and every component
  /// that depends on them (that links to one of their fields, or to one of them, directly or
  /// through others), in scene order, then lets every component see the graph again
  /// (bwdInit). What no edit reaches is left as it is: meshes, rest stiffness, the symbolic
  /// analyses of the linear solvers. Then, as reinit(), the time is 0 and the state after this
  /// call is what reset() returns to. Returns how many components were re-initialised.
  int reinit(const std::vector<Component*>& edited);
  /// The components the last reinit(edited) re-initialised, in scene order.
  const std::vector<Component*>& lastReinitialized() const { return last_reinitialized_; }

  /// The field `path` ("/Needle/controller.maxDepth": a component's absolute path, a dot, the
  /// field's name) as a typed handle. Throws InputError naming the scene file when there is no
  /// such component or field, or the field holds another type than T.
  template <class T>
  FieldHandle<T> field(const std::string& path);
  /// The component at `path` ("/Needle/guide") as a T; throws InputError as field() does.
  template <class T>
  T& component(const std::string& path);

  double time() const { return root_->time(); }
  /// Time step in s: the root node's dt.
  double dt() const { return root_->dt(); }

 private:
  Component& findComponentOrThrow(const std::string& path, const char* wanted);
  /// Each component's dependents (those that link to it or to its fields), built after init.
  const std::vector<std::vector<Component*>>& dependents();
  void resolveLinks();
  /// Points `link` (of `owner`, in node `context`) at the component `text` ("@path") names.
  void resolveLink(DataOwner& owner, Node& context, const Component* self, BaseLink& link,
                   const std::string& text);
  void pullAndValidate(DataOwner& owner);
  void throwIfErrors(int errors_before);

  Diagnostics diagnostics_;
  TimingStats timing_;
  SceneEnvironment environment_;
  std::unique_ptr<Node> root_;
  bool initialized_ = false;
  std::vector<Component*> order_;                    // every component, scene order (after init)
  std::vector<std::vector<Component*>> dependents_;  // by position in order_
  std::vector<Component*> last_reinitialized_;
  SceneState initial_;  // saved by init() and reinit(): what reset() restores
};

template <class T>
FieldHandle<T> Scene::field(const std::string& path) {
  const std::size_t dot = path.rfind('.');
  const std::size_t slash = path.rfind('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
    throw InputError(file() + ": \"" + path +
                     "\" is not a field's path (expected \"/Node/component.field\")");
  Component& owner = findComponentOrThrow(path.substr(0, dot), "a component");
  BaseData* base = owner.findField(path.substr(dot + 1));
  if (!base)
    throw InputError(file() + ": " + owner.describe() + " has no field '" + path.substr(dot + 1) +
                     "'");
  auto* typed = dynamic_cast<Data<T>*>(base);
  if (!typed)
    throw InputError(file() + ": " + owner.describe() + ": field '" + base->name() +
                     "' is of type " + base->typeName() + ", not " + DataTraits<T>::kTypeName);
  return FieldHandle<T>(*typed, owner);
}

template <class T>
T& Scene::component(const std::string& path) {
  Component& found = findComponentOrThrow(path, "a component");
  auto* typed = dynamic_cast<T*>(&found);
  if (!typed)
    throw InputError(file() + ": " + found.describe() + " at \"" + path +
                     "\" is not of the expected kind");
  return *typed;
}

}  // namespace haystack
