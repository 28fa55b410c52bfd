#include "framework/factory.h"

#include "framework/error.h"
#include "framework/string_distance.h"

namespace haystack {

void Factory::add(const std::string& class_name, const std::string& template_name, Creator creator,
                  const std::string& description) {
  Entry& entry = entries_[class_name];
  entry.class_name = class_name;
  if (!description.empty()) entry.description = description;
  HAYSTACK_ASSERT(!entry.creators.count(template_name),
                  "registered twice: " + class_name + "<" + template_name + ">");
  if (entry.creators.empty()) entry.default_template = template_name;
  entry.creators[template_name] = std::move(creator);
}

void Factory::addAlias(const std::string& alias, const std::string& class_name) {
  HAYSTACK_ASSERT(entries_.count(class_name), "alias of an unregistered class: " + class_name);
  aliases_[alias] = class_name;
}

void Factory::addTemplateAlias(const std::string& alias, const std::string& template_name) {
  template_aliases_[alias] = template_name;
}

void Factory::addIgnored(const std::string& class_name, const std::string& reason) {
  ignored_[class_name] = reason;
}

bool Factory::isIgnored(const std::string& class_name, std::string* reason) const {
  auto it = ignored_.find(class_name);
  if (it == ignored_.end()) return false;
  if (reason) *reason = it->second;
  return true;
}

void Factory::addInertAttributes(const std::string& class_name,
                                 const std::vector<std::string>& names, const std::string& reason) {
  for (const auto& name : names) inert_attributes_[{class_name, name}] = reason;
}

bool Factory::isInertAttribute(const std::string& class_name, const std::string& attribute,
                               std::string* reason) const {
  for (const std::string& owner : {class_name, std::string()}) {
    if (owner.empty() && class_name == "Node") continue;  // nodes have their own list
    auto it = inert_attributes_.find({owner, attribute});
    if (it == inert_attributes_.end()) continue;
    if (reason) *reason = it->second;
    return true;
  }
  return false;
}

void Factory::addDefaultOnlyAttributes(const std::string& class_name,
                                       const std::map<std::string, std::string>& names,
                                       const std::string& reason) {
  for (const auto& [name, value] : names)
    default_only_attributes_[{class_name, name}] = {value, reason};
}

bool Factory::isDefaultOnlyAttribute(const std::string& class_name, const std::string& attribute,
                                     std::string* default_value, std::string* reason) const {
  for (const std::string& owner : {class_name, std::string()}) {
    if (owner.empty() && class_name == "Node") continue;
    auto it = default_only_attributes_.find({owner, attribute});
    if (it == default_only_attributes_.end()) continue;
    if (default_value) *default_value = it->second.first;
    if (reason) *reason = it->second.second;
    return true;
  }
  return false;
}

std::vector<std::string> Factory::inertAttributeNames(const std::string& class_name) const {
  std::vector<std::string> names;
  for (const auto& [key, reason] : inert_attributes_)
    if (key.first == class_name || (key.first.empty() && class_name != "Node"))
      names.push_back(key.second);
  for (const auto& [key, entry] : default_only_attributes_)
    if (key.first == class_name || (key.first.empty() && class_name != "Node"))
      names.push_back(key.second);
  return names;
}

const Factory::Entry* Factory::find(const std::string& class_name) const {
  auto it = entries_.find(class_name);
  if (it != entries_.end()) return &it->second;
  auto alias = aliases_.find(class_name);
  if (alias != aliases_.end()) return &entries_.at(alias->second);
  return nullptr;
}

std::string Factory::canonicalTemplate(const std::string& template_name) const {
  auto it = template_aliases_.find(template_name);
  return it == template_aliases_.end() ? template_name : it->second;
}

bool Factory::hasTemplate(const std::string& class_name, const std::string& template_name) const {
  const Entry* entry = find(class_name);
  return entry && entry->creators.count(canonicalTemplate(template_name));
}

std::unique_ptr<Component> Factory::create(const std::string& class_name,
                                           const std::string& template_name,
                                           const std::string& context_template,
                                           std::string& error) const {
  const Entry* entry = find(class_name);
  if (!entry) {
    error = "unknown component \"" + class_name + "\"" + didYouMean(class_name, knownNames());
    return nullptr;
  }
  std::string chosen;
  if (!template_name.empty()) {
    chosen = canonicalTemplate(template_name);
    if (!entry->creators.count(chosen)) {
      std::vector<std::string> valid;
      for (const auto& [t, c] : entry->creators)
        if (!t.empty()) valid.push_back(t);
      if (valid.empty()) {
        error = "attribute 'template': " + entry->class_name + " takes no template, got \"" +
                template_name + "\"";
      } else {
        error = "attribute 'template': " + describeChoices(valid, template_name);
      }
      return nullptr;
    }
  } else if (!context_template.empty() && entry->creators.count(context_template)) {
    chosen = context_template;
  } else {
    chosen = entry->default_template;
  }
  auto component = entry->creators.at(chosen)();
  component->setClassName(class_name, chosen);  // as written, for messages
  return component;
}

std::vector<std::string> Factory::knownNames() const {
  std::vector<std::string> names;
  for (const auto& [name, entry] : entries_) names.push_back(name);
  for (const auto& [alias, target] : aliases_) names.push_back(alias);
  for (const auto& [name, reason] : ignored_) names.push_back(name);
  return names;
}

}  // namespace haystack
