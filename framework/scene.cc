#include "framework/scene.h"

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

Scene::Scene(std::shared_ptr<ResourceCache> resources, std::string scene_file) {
  environment_.diagnostics = &diagnostics_;
  environment_.timing = &timing_;
  environment_.resources = resources ? std::move(resources) : std::make_shared<ResourceCache>();
  environment_.scene_file = std::move(scene_file);
  root_ = std::make_unique<Node>("root");
  root_->setEnvironment(&environment_);
}

Scene::~Scene() = default;

void Scene::resolveLink(DataOwner& owner, Node& context, const Component* self, BaseLink& link,
                        const std::string& text) {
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
  root_->forEachNode([&](Node& n) { pullAndValidate(n); });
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
  root_->setTime(0.0);
  initialized_ = true;
}

void Scene::step() {
  HAYSTACK_ASSERT(initialized_, "Scene::step() before init()");
  auto* loop = root_->get<BaseAnimationLoop>();
  HAYSTACK_ASSERT(loop != nullptr, "no animation loop at the root (init() adds one)");
  loop->step(*root_, root_->dt());
}

void Scene::step(int count) {
  for (int i = 0; i < count; ++i) step();
}

void Scene::reset() {
  root_->forEachComponent([](Component& c) { c.reset(); });
  root_->setTime(0.0);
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
  root_->setTime(0.0);
}

}  // namespace haystack
