#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "framework/factory.h"
#include "framework/resource_cache.h"
#include "framework/scene.h"

namespace haystack {

/// One XML element of a scene file, as written.
struct SceneElement {
  std::string tag;
  int line = 0;
  struct Attribute {
    std::string name;
    std::string value;
    int line = 0;
  };
  std::vector<Attribute> attributes;
  std::vector<SceneElement> children;
};

/// A parsed scene file: the element tree, ready to be instantiated any number of times.
struct SceneDescription {
  std::string file;  // as given, used in messages
  SceneElement root;
};

/// Largest scene file read, bytes (256 MiB: SOFA's saved scenes with inline states of 10^6
/// nodes stay well below; large data belongs in mesh files).
inline constexpr std::uintmax_t kMaxSceneFileBytes = std::uintmax_t{256} << 20;

/// Reads a scene file (.xml or .scn, SOFA's syntax). Throws InputError when the file is missing,
/// unreadable, larger than kMaxSceneFileBytes, not well-formed XML or has more than one root
/// element, naming the file and line.
SceneDescription parseSceneFile(const std::string& path);
/// The same from text; `file_label` names it in messages.
SceneDescription parseSceneText(const std::string& xml, const std::string& file_label);

struct SceneOptions {
  /// Shared between instances: meshes and other read-only data are loaded once.
  std::shared_ptr<ResourceCache> resources;
  /// Whether to call Scene::init() (false lets a caller edit the graph first).
  bool init = true;
  /// Threads for the work inside a step, shared with whatever else the caller runs on them
  /// (Node::threadPool()); null: that work runs on the stepping thread.
  std::shared_ptr<ThreadPool> pool;
};

/// Builds a Scene from a description: nodes, components, attributes, then init().
/// Throws SceneError listing every problem found (unknown classes and attributes with the closest
/// valid name, malformed values, dangling links, component errors from init()).
std::unique_ptr<Scene> instantiateScene(const SceneDescription& description, const Factory& factory,
                                        const SceneOptions& options = {});

/// parseSceneFile + instantiateScene.
std::unique_ptr<Scene> loadScene(const std::string& path, const Factory& factory,
                                 const SceneOptions& options = {});

}  // namespace haystack
