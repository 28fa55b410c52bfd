#pragma once

#include <memory>
#include <string>

#include "framework/diagnostics.h"
#include "framework/error.h"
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

/// A scene graph with its diagnostics and lifecycle: one simulation instance.
/// Several Scenes may be made from one SceneDescription and stepped on different threads; they
/// share only the read-only ResourceCache.
class Scene {
 public:
  explicit Scene(std::shared_ptr<ResourceCache> resources = nullptr, std::string scene_file = "");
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
  /// One time step of dt() seconds with the root's animation loop.
  void step();
  /// Several steps.
  void step(int count);
  /// Back to exactly the state right after init(), time included.
  void reset();
  /// Applies edits of fields made from code: re-reads linked values and re-initialises every
  /// component in scene order. Throws SceneError on errors (e.g. an edited value out of range).
  void reinit();

  double time() const { return root_->time(); }
  /// Time step in s: the root node's dt.
  double dt() const { return root_->dt(); }

 private:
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
};

}  // namespace haystack
