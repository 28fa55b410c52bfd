#include "framework/scene.h"

#include <algorithm>
#include <map>
#include <sstream>

#include "framework/base_animation_loop.h"
#include "framework/data.h"
#include "framework/link.h"
#include "framework/string_distance.h"

namespace haystack {

namespace {

/// Names of the components reachable by a link from `node` (for suggestions).
std::vector<std::string> reachableNames(Node& node) {
  std::vector<std::string> names;
  for (Node* n = &node; n; n = n->parent())
    for (const auto& c : n->components()) names.push_back(c->name());
  for (const auto& child : node.children())
    for (const auto& c : child->components()) names.push_back(child->name() + "/" + c->name());
  if (node.parent()) {
    for (const auto& c : node.parent()->components()) names.push_back("../" + c->name());
  }
  if (node.parent())
    for (const auto& sibling : node.parent()->children())
      for (const auto& c : sibling->components())
        names.push_back("../" + sibling->name() + "/" + c->name());
  return names;
}

void reportAt(Diagnostics& diagnostics, const DataOwner& owner, const std::string& message) {
  diagnostics.report({Severity::kError, owner.source(), owner.describe(), owner.path(), message});
}

/// Splits "@../loader.position" into the object path "../loader" and the field "position".
bool splitFieldLink(const std::string& text, std::string& object, std::string& field) {
  std::string path = text.substr(1);
  const std::size_t slash = path.rfind('/');
  const std::size_t dot = path.rfind('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return false;
  object = path.substr(0, dot);
  field = path.substr(dot + 1);
  return !object.empty() && object != "." && !field.empty();
}

Node* nodeOf(DataOwner& owner) {
  if (auto* c = dynamic_cast<Component*>(&owner)) return c->node();
  return dynamic_cast<Node*>(&owner);
}

}  // namespace

Scene::Scene(std::shared_ptr<ResourceCache> resources, std::string scene_file,
             std::shared_ptr<ThreadPool> pool) {
  environment_.diagnostics = &diagnostics_;
  environment_.timing = &timing_;
  environment_.resources = resources ? std::move(resources) : std::make_shared<ResourceCache>();
  environment_.scene_file = std::move(scene_file);
  environment_.pool = std::move(pool);
  root_ = std::make_unique<Node>("root");
  root_->setEnvironment(&environment_);
}

Scene::~Scene() {
  // Every component still exists while any of them cleans up.
  if (root_) root_->forEachComponent([](Component& c) { c.cleanup(); });
}

void Scene::resolveLink(DataOwner& owner, Node& context, const Component* self, BaseLink& link,
                        const std::string& text) {
  if (!text.empty() && text[0] != '@' && text.find_first_of(" \t\n") == std::string::npos &&
      (link.name() == "object1" || link.name() == "object2")) {
    // SOFA's older scenes name an interaction's objects without '@' (object1="M1"): taken as
    // "@M1", with a warning.
    diagnostics_.report({Severity::kWarning, owner.source(), owner.describe(), owner.path(),
                         "attribute '" + link.name() + "': \"" + text +
                             "\" is read as the link \"@" + text + "\" (SOFA's older syntax)"});
    resolveLink(owner, context, self, link, "@" + text);
    return;
  }
  if (text.size() < 2 || text[0] != '@') {
    reportAt(diagnostics_, owner,
             "attribute '" + link.name() + "': expected a link such as \"@../dofs\", got \"" +
                 text + "\"");
    return;
  }
  Component* target = context.findComponent(text.substr(1), self);
  if (!target) {
    // SOFA lets a link name a node ("@../", "@/Liver"): it means the node's first component
    // of the kind the link wants (its mechanical state, for a mapping's input).
    std::string node_path = text.substr(1);
    if (node_path.empty()) node_path = ".";
    if (Node* target_node = context.findNode(node_path)) {
      bool found = false;
      for (const auto& c : target_node->components())
        if (link.setTarget(c.get())) {
          found = true;
          break;
        }
      if (!found)
        reportAt(diagnostics_, owner,
                 "attribute '" + link.name() + "': node " + target_node->path() + " (from \"" +
                     text + "\") has no " + link.expected());
      return;
    }
    reportAt(diagnostics_, owner,
             "attribute '" + link.name() + "': no component \"" + text.substr(1) +
                 "\" for link \"" + text + "\"" +
                 didYouMean(text.substr(1), reachableNames(context)));
    return;
  }
  if (!link.setTarget(target)) {
    reportAt(diagnostics_, owner,
             "attribute '" + link.name() + "': \"" + text + "\" is " + target->describe() +
                 ", expected a " + link.expected());
  }
}

void Scene::resolveLinks() {
  std::vector<DataOwner*> owners;
  root_->forEachNode([&](Node& n) {
    owners.push_back(&n);
    for (const auto& c : n.components()) owners.push_back(c.get());
  });
  for (DataOwner* owner : owners) {
    Node* context = nodeOf(*owner);
    const Component* self = dynamic_cast<Component*>(owner);
    // Data links: "@object.field"
    for (BaseData* data : owner->fields()) {
      if (!data->hasPendingLink()) continue;
      const std::string& text = data->linkText();
      std::string object_path, field_name;
      if (!splitFieldLink(text, object_path, field_name)) {
        reportAt(diagnostics_, *owner,
                 "attribute '" + data->name() + "': expected a link to a field such as " +
                     "\"@loader.position\", got \"" + text + "\"");
        continue;
      }
      Component* source = context->findComponent(object_path, self);
      if (!source) {
        reportAt(diagnostics_, *owner,
                 "attribute '" + data->name() + "': no component \"" + object_path +
                     "\" for link \"" + text + "\"" +
                     didYouMean(object_path, reachableNames(*context)));
        continue;
      }
      BaseData* parent = source->findField(field_name);
      if (!parent) {
        reportAt(diagnostics_, *owner,
                 "attribute '" + data->name() + "': " + source->describe() + " has no field '" +
                     field_name + "'" + didYouMean(field_name, source->attributeNames()));
        continue;
      }
      if (!data->canLinkFrom(*parent)) {
        reportAt(diagnostics_, *owner,
                 "attribute '" + data->name() + "': cannot link a " + data->typeName() + " to " +
                     source->describe() + "'s '" + field_name + "', a " + parent->typeName());
        continue;
      }
      data->setParent(parent, text);
    }
    // Component links: "@path", or for a MultiLink "@path1 @path2 ..."
    for (BaseLink* link : owner->links()) {
      if (!link->isSet()) continue;
      link->clearTargets();
      std::vector<std::string> paths;
      std::istringstream words(link->pathText());
      for (std::string word; words >> word;) paths.push_back(word);
      if (paths.size() > 1 && !link->isMultiple()) {
        reportAt(diagnostics_, *owner,
                 "attribute '" + link->name() + "': takes one link, got " +
                     std::to_string(paths.size()) + " (\"" + link->pathText() + "\")");
        continue;
      }
      // One path, or none (blank text): resolved as written, so that it is reported.
      if (paths.size() <= 1) paths = {link->pathText()};
      for (const std::string& text : paths) resolveLink(*owner, *context, self, *link, text);
    }
    // SOFA's src="@loader": every field not given takes the loader's field of the same name.
    if (!owner->sourceLink().empty()) {
      const std::string& text = owner->sourceLink();
      Component* source = text.size() > 1 && text[0] == '@'
                              ? context->findComponent(text.substr(1), self)
                              : nullptr;
      if (!source) {
        reportAt(diagnostics_, *owner,
                 "attribute 'src': no component for link \"" + text + "\"" +
                     (text.size() > 1 ? didYouMean(text.substr(1), reachableNames(*context))
                                      : std::string()));
        continue;
      }
      for (BaseData* data : owner->fields()) {
        if (data->isSet() || data->name() == "name") continue;
        BaseData* parent = source->findField(data->name());
        if (parent && parent->isSourceLinkable() && data->canLinkFrom(*parent))
          data->setParent(parent, text + "." + data->name(), /*only_if_set=*/true);
      }
    }
  }
}

void Scene::pullAndValidate(DataOwner& owner) {
  for (BaseData* data : owner.fields()) {
    std::string error;
    if (!data->pullFromParent(error) ||
        (data->parent() && data->isSet() && !data->validate(error))) {
      reportAt(diagnostics_, owner,
               "attribute '" + data->name() + "': " + error +
                   (data->parent() ? " (from " + data->linkText() + ")" : ""));
    }
  }
}

void Scene::throwIfErrors(int errors_before) {
  if (diagnostics_.errorCount() > errors_before) throw SceneError(diagnostics_.formatErrors());
}

void Scene::init() {
  const int errors_before = diagnostics_.errorCount();
  resolveLinks();
  throwIfErrors(errors_before);
  root_->forEachNode([&](Node& n) {
    pullAndValidate(n);
    // SOFA's time is one for the whole graph: a child's would be silently overridden.
    const BaseData* time = n.findField("time");
    if (&n != root_.get() && time && time->isSet() &&
        time->print() != root_->findField("time")->print())
      diagnostics_.report({Severity::kWarning, n.source(), n.describe(), n.path(),
                           "attribute 'time': only the root's is read (" +
                               root_->findField("time")->print() + " s); this node's " +
                               time->print() + " s is not used"});
  });
  root_->forEachComponent([&](Component& c) {
    pullAndValidate(c);
    c.init();
  });
  throwIfErrors(errors_before);
  // Solvers and loops see the finished graph: a second pass, children before parents.
  std::vector<Component*> all;
  root_->forEachComponent([&](Component& c) { all.push_back(&c); });
  for (auto it = all.rbegin(); it != all.rend(); ++it) (*it)->bwdInit();
  throwIfErrors(errors_before);
  root_->setTime(root_->startTime());
  order_ = all;
  dependents_.clear();
  initialized_ = true;
  initial_ = saveState();
}

void Scene::step() {
  HAYSTACK_ASSERT(initialized_, "Scene::step() before init()");
  auto* loop = root_->get<BaseAnimationLoop>();
  HAYSTACK_ASSERT(loop != nullptr, "no animation loop at the root (init() adds one)");
  const int errors_before = diagnostics_.errorCount();
  loop->step(*root_, root_->dt());
  if (diagnostics_.errorCount() > errors_before)
    throw SimulationError("the step at t = " + std::to_string(root_->time()) + " s failed:\n" +
                          diagnostics_.formatErrors(errors_before));
}

void Scene::step(int count) {
  for (int i = 0; i < count; ++i) step();
}

void Scene::reset() {
  HAYSTACK_ASSERT(initialized_, "Scene::reset() before init()");
  restoreState(initial_);
}

Component& Scene::findComponentOrThrow(const std::string& path, const char* wanted) {
  Component* found = root_->findComponent(path);
  if (!found)
    throw InputError(file() + ": no component \"" + path + "\" (expected " + wanted + ")");
  return *found;
}

const std::vector<std::vector<Component*>>& Scene::dependents() {
  if (!dependents_.empty() || order_.empty()) return dependents_;
  std::map<const Component*, std::size_t> position;
  for (std::size_t i = 0; i < order_.size(); ++i) position[order_[i]] = i;
  dependents_.assign(order_.size(), {});
  auto depends = [&](const Component* on, Component* dependent) {
    auto it = position.find(on);
    if (it == position.end() || on == dependent) return;
    auto& list = dependents_[it->second];
    if (std::find(list.begin(), list.end(), dependent) == list.end()) list.push_back(dependent);
  };
  for (Component* c : order_) {
    for (BaseData* data : c->fields())
      if (data->parent()) depends(dynamic_cast<const Component*>(data->parent()->owner()), c);
    for (BaseLink* link : c->links())
      for (Component* target : link->targets()) depends(target, c);
  }
  return dependents_;
}

int Scene::reinit(const std::vector<Component*>& edited) {
  HAYSTACK_ASSERT(initialized_, "Scene::reinit(edited) before init()");
  const auto& graph = dependents();
  std::map<const Component*, std::size_t> position;
  for (std::size_t i = 0; i < order_.size(); ++i) position[order_[i]] = i;
  // The edited components and everything downstream of them, by position in scene order.
  std::vector<char> touched(order_.size(), 0);
  std::vector<std::size_t> pending;
  for (Component* c : edited) {
    auto it = position.find(c);
    HAYSTACK_ASSERT(it != position.end(), "Scene::reinit: a component of another scene");
    if (!touched[it->second]) pending.push_back(it->second);
    touched[it->second] = 1;
  }
  while (!pending.empty()) {
    const std::size_t i = pending.back();
    pending.pop_back();
    for (Component* d : graph[i]) {
      const std::size_t j = position.at(d);
      if (!touched[j]) {
        touched[j] = 1;
        pending.push_back(j);
      }
    }
  }
  const int errors_before = diagnostics_.errorCount();
  last_reinitialized_.clear();
  for (std::size_t i = 0; i < order_.size(); ++i) {
    if (!touched[i]) continue;
    Component& c = *order_[i];
    pullAndValidate(c);
    std::string error;
    for (BaseData* data : c.fields())
      if (!data->validate(error)) c.error(*data, error);
    c.reinit();
    last_reinitialized_.push_back(&c);
  }
  const int count = static_cast<int>(last_reinitialized_.size());
  for (auto it = order_.rbegin(); it != order_.rend(); ++it) (*it)->bwdInit();
  throwIfErrors(errors_before);
  root_->setTime(root_->startTime());
  initial_ = saveState();
  return count;
}

SceneState Scene::saveState() const {
  SceneState state;
  root_->forEachComponent([&](Component& c) {
    state.components.emplace_back();
    c.saveState(state.components.back());
    state.paths.push_back(c.path());
  });
  state.time = root_->time();
  return state;
}

void Scene::restoreState(const SceneState& state) {
  std::size_t i = 0;
  root_->forEachComponent([&](Component& c) {
    HAYSTACK_ASSERT(i < state.paths.size() && state.paths[i] == c.path(),
                    "restoring a state saved from another scene (at " + c.path() + ")");
    StateArchive reader = state.components[i];  // its own read position, shared values
    reader.rewind();
    c.restoreState(reader);
    HAYSTACK_ASSERT(reader.atEnd(),
                    "restoreState read less than saveState wrote (" + c.path() + ")");
    ++i;
  });
  HAYSTACK_ASSERT(i == state.paths.size(), "restoring a state saved from another scene");
  root_->setTime(state.time);
}

void Scene::reinit() {
  const int errors_before = diagnostics_.errorCount();
  root_->forEachNode([&](Node& n) { pullAndValidate(n); });
  root_->forEachComponent([&](Component& c) {
    pullAndValidate(c);
    std::string error;
    for (BaseData* data : c.fields())
      if (!data->validate(error)) c.error(*data, error);
    c.reinit();
  });
  std::vector<Component*> all;
  root_->forEachComponent([&](Component& c) { all.push_back(&c); });
  for (auto it = all.rbegin(); it != all.rend(); ++it) (*it)->bwdInit();
  throwIfErrors(errors_before);
  root_->setTime(root_->startTime());
  initial_ = saveState();
}

}  // namespace haystack
