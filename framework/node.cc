#include "framework/node.h"

#include <cstdlib>
#include <filesystem>

#include "framework/error.h"

namespace haystack {

Node::Node(std::string name, Node* parent)
    : name_(this, "name", std::move(name), "", "name of the node"),
      dt_(this, "dt", 0.01, "s", "time step of the simulation below this node",
          check::positiveNumber),
      gravity_(this, "gravity", Vec3(0, -9.81, 0), "m/s^2", "gravity, in the world frame"),
      activated_(this, "activated", true, "", "whether this subtree is simulated"),
      animate_(this, "animate", false, "", "SOFA's start-animating flag; accepted, not used"),
      start_time_(this, "time", 0.0, "s",
                  "simulated time at the start (SOFA's current time; read at the root)"),
      sleeping_(this, "sleeping", false, "",
                "SOFA's sleeping node: left out of the simulation, as when not activated"),
      bbox_unused_(this, "bbox", {}, "m",
                   "SOFA's display bounding box: xmin ymin zmin xmax ymax zmax (not used)",
                   [](const std::vector<double>& v) -> std::optional<std::string> {
                     if (v.empty() || v.size() == 6) return std::nullopt;
                     return "expected 6 numbers (xmin ymin zmin xmax ymax zmax), got " +
                            std::to_string(v.size());
                   }),
      parent_(parent),
      own_resources_(parent ? nullptr : std::make_shared<ResourceCache>()) {}

Node::~Node() = default;

Node& Node::root() { return parent_ ? parent_->root() : *this; }
const Node& Node::root() const { return parent_ ? parent_->root() : *this; }

Node& Node::addChild(std::string name) {
  children_.push_back(std::make_unique<Node>(std::move(name), this));
  return *children_.back();
}

Component& Node::addComponent(std::unique_ptr<Component> component) {
  HAYSTACK_ASSERT(component != nullptr, "null component");
  component->attachTo(this);
  components_.push_back(std::move(component));
  return *components_.back();
}

std::string Node::path() const {
  if (!parent_) return "/";
  const std::string base = parent_->path();
  return (base == "/" ? base : base + "/") + name();
}

double Node::dt() const {
  if (dt_.isSet() || !parent_) return dt_.value();
  return parent_->dt();
}

Vec3 Node::gravity() const {
  if (gravity_.isSet() || !parent_) return gravity_.value();
  return parent_->gravity();
}

void Node::forEachNode(const std::function<void(Node&)>& visit) {
  visit(*this);
  for (auto& child : children_) child->forEachNode(visit);
}

void Node::forEachComponent(const std::function<void(Component&)>& visit) {
  for (auto& c : components_) visit(*c);
  for (auto& child : children_) child->forEachComponent(visit);
}

Node* Node::findNode(std::string_view path) {
  Node* current = this;
  if (!path.empty() && path.front() == '/') {
    current = &root();
    path.remove_prefix(1);
  }
  while (!path.empty()) {
    const std::size_t slash = path.find('/');
    const std::string_view part = path.substr(0, slash);
    path = slash == std::string_view::npos ? std::string_view() : path.substr(slash + 1);
    if (part.empty() || part == ".") continue;
    if (part == "..") {
      if (!current->parent_) return nullptr;
      current = current->parent_;
      continue;
    }
    Node* next = nullptr;
    for (auto& child : current->children_)
      if (child->name() == part) next = child.get();
    if (!next) return nullptr;
    current = next;
  }
  return current;
}

Component* Node::findComponent(std::string_view path, const Component* from) {
  if (path == "[-1]") {
    Component* previous = nullptr;
    for (auto& c : components_) {
      if (c.get() == from) return previous;
      previous = c.get();
    }
    return from ? nullptr : previous;
  }
  const std::size_t slash = path.rfind('/');
  if (slash == std::string_view::npos) {
    // A bare name: this node, then the ancestors (SOFA's search upwards).
    for (Node* n = this; n; n = n->parent_)
      for (auto& c : n->components_)
        if (c->name() == path) return c.get();
    return nullptr;
  }
  Node* owner = findNode(path.substr(0, slash == 0 ? 1 : slash));
  if (!owner) return nullptr;
  const std::string_view name = path.substr(slash + 1);
  for (auto& c : owner->components_)
    if (c->name() == name) return c.get();
  return nullptr;
}

Diagnostics& Node::diagnostics() const {
  const Node& r = root();
  return r.environment_ && r.environment_->diagnostics ? *r.environment_->diagnostics
                                                       : r.own_diagnostics_;
}

ResourceCache& Node::resources() const {
  const Node& r = root();
  if (r.environment_ && r.environment_->resources) return *r.environment_->resources;
  return *r.own_resources_;
}

TimingStats& Node::timing() const {
  const Node& r = root();
  return r.environment_ && r.environment_->timing ? *r.environment_->timing : r.own_timing_;
}

ThreadPool* Node::threadPool() const { return environment_ ? environment_->pool.get() : nullptr; }

const std::string& Node::sceneFile() const {
  static const std::string kNone;
  const Node& r = root();
  return r.environment_ ? r.environment_->scene_file : kNone;
}

std::vector<std::string> sofaDataPath() {
  std::vector<std::string> folders;
  const char* env = std::getenv("SOFA_DATA_PATH");
  if (!env) return folders;
  std::string list = env;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t colon = list.find(':', start);
    const std::string folder =
        list.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
    if (!folder.empty()) folders.push_back(folder);
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  return folders;
}

std::string Node::resolveFile(const std::string& filename) const {
  namespace fs = std::filesystem;
  const fs::path given(filename);
  if (given.is_absolute()) return filename;
  std::error_code ec;
  if (!sceneFile().empty()) {
    const fs::path beside = fs::path(sceneFile()).parent_path() / given;
    if (fs::exists(beside, ec)) return beside.string();
  }
  if (fs::exists(given, ec)) return filename;
  // SOFA's data repository: a path like "mesh/dragon.obj" relative to SOFA's share/ folder.
  for (const std::string& folder : sofaDataPath()) {
    const fs::path candidate = fs::path(folder) / given;
    if (fs::exists(candidate, ec)) return candidate.string();
  }
  return filename;
}

}  // namespace haystack
