#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "framework/component.h"
#include "framework/data.h"
#include "framework/data_owner.h"
#include "framework/diagnostics.h"
#include "framework/resource_cache.h"
#include "framework/thread_pool.h"
#include "framework/timing.h"

namespace haystack {

/// What a scene provides to all its nodes: where messages go, the shared read-only resources,
/// and the file it was read from (relative file names in it are relative to its folder).
struct SceneEnvironment {
  Diagnostics* diagnostics = nullptr;
  std::shared_ptr<ResourceCache> resources;
  std::string scene_file;
  TimingStats* timing = nullptr;
  /// Threads for work inside a step (may be null: then such work runs on the stepping thread).
  std::shared_ptr<ThreadPool> pool;
};

/// Where a node looks for an object of some type.
enum class Search { kLocal, kUp, kDown };

/// The folders of SOFA's data repository, from $SOFA_DATA_PATH (colon-separated), in order:
/// where a relative file name is looked for after the scene's folder and the working directory.
std::vector<std::string> sofaDataPath();

/// A node of the scene graph: named, holding components and child nodes, with a context
/// (time step, gravity) that children inherit unless they set their own.
class Node : public DataOwner {
 public:
  explicit Node(std::string name, Node* parent = nullptr);
  ~Node() override;

  const std::string& name() const { return name_.value(); }
  Node* parent() const { return parent_; }
  Node& root();
  const Node& root() const;
  const std::vector<std::unique_ptr<Node>>& children() const { return children_; }
  const std::vector<std::unique_ptr<Component>>& components() const { return components_; }

  Node& addChild(std::string name);
  /// Takes ownership; returns the component for further set-up.
  Component& addComponent(std::unique_ptr<Component> component);
  template <class T>
  T& add(std::unique_ptr<T> component) {
    T& ref = *component;
    addComponent(std::move(component));
    return ref;
  }

  std::string describe() const override { return "Node '" + name() + "'"; }
  std::string path() const override;

  /// Time step in s: this node's `dt` if set, else the parent's; 0.01 at the root by default.
  double dt() const;
  /// Gravity in m/s², world frame: this node's if set, else the parent's; (0, -9.81, 0) at the
  /// root.
  Vec3 gravity() const;
  /// Simulated time in s, kept by the root.
  double time() const { return root().time_; }
  void setTime(double t) { root().time_ = t; }
  /// Whether this subtree takes part in the simulation (SOFA's `activated`, and not `sleeping`).
  bool isActive() const { return activated_.value() && !sleeping_.value(); }
  /// s: the simulated time a run starts from (the root's `time`, SOFA's Node time; 0 by default).
  double startTime() const { return *root().start_time_; }

  /// The first component of type T found locally, or up the ancestors, or down the subtree.
  template <class T>
  T* get(Search search = Search::kLocal) const {
    for (const auto& c : components_)
      if (auto* t = dynamic_cast<T*>(c.get())) return t;
    if (search == Search::kUp && parent_) return parent_->get<T>(Search::kUp);
    if (search == Search::kDown)
      for (const auto& child : children_)
        if (auto* t = child->get<T>(Search::kDown)) return t;
    return nullptr;
  }
  /// All components of type T in this node (kLocal) or this subtree (kDown), in scene order.
  template <class T>
  std::vector<T*> getAll(Search search = Search::kLocal) const {
    std::vector<T*> out;
    collect<T>(out, search == Search::kDown);
    return out;
  }

  /// Calls `visit` on every node of the subtree, parents before children.
  void forEachNode(const std::function<void(Node&)>& visit);
  /// Calls `visit` on every component of the subtree, in scene order (depth first).
  void forEachComponent(const std::function<void(Component&)>& visit);

  /// Finds a child node by relative path "a/b", "../c", or absolute "/a".
  Node* findNode(std::string_view path);
  /// Finds a component by SOFA's link syntax without the '@': "dofs" (this node, then up the
  /// ancestors), "../dofs", "child/dofs", "/Liver/dofs", "[-1]" (the component before `from`).
  Component* findComponent(std::string_view path, const Component* from = nullptr);

  /// The diagnostics sink of the scene this node belongs to.
  Diagnostics& diagnostics() const;
  /// The read-only resources shared between instances of the scene.
  ResourceCache& resources() const;
  /// Where components record the time of their phases (assembly, factorisation, ...).
  TimingStats& timing() const;
  /// The threads the scene's owner gave for work inside a step (a FreeMotionAnimationLoop's
  /// parallelODESolving); null when it gave none (the work then runs on the stepping thread,
  /// with the same result).
  ThreadPool* threadPool() const;
  /// The scene file this graph was read from ("" when built in code).
  const std::string& sceneFile() const;
  /// Makes a file name from the scene usable: relative to the scene file's folder when it exists
  /// there, else to the working directory, else to the first folder of sofaDataPath() that has
  /// it; as given when none has it.
  std::string resolveFile(const std::string& filename) const;
  void setEnvironment(const SceneEnvironment* environment) { environment_ = environment; }

 private:
  template <class T>
  void collect(std::vector<T*>& out, bool recursive) const {
    for (const auto& c : components_)
      if (auto* t = dynamic_cast<T*>(c.get())) out.push_back(t);
    if (recursive)
      for (const auto& child : children_) child->collect<T>(out, true);
  }

  Data<std::string> name_;
  Data<double> dt_;
  Data<Vec3> gravity_;
  Data<bool> activated_;
  Data<bool> animate_;
  Data<double> start_time_;
  Data<bool> sleeping_;
  Data<std::vector<double>> bbox_unused_;  // SOFA's display box: accepted, checked, not used

  Node* parent_ = nullptr;
  std::vector<std::unique_ptr<Node>> children_;
  std::vector<std::unique_ptr<Component>> components_;
  double time_ = 0.0;
  const SceneEnvironment* environment_ = nullptr;
  // Used by a root that belongs to no Scene (a graph built by hand in a test).
  mutable Diagnostics own_diagnostics_;
  std::shared_ptr<ResourceCache> own_resources_;
  mutable TimingStats own_timing_;
};

}  // namespace haystack
