#include "framework/data_owner.h"

#include "framework/data.h"
#include "framework/link.h"

namespace haystack {

BaseData* DataOwner::findField(std::string_view name) const {
  for (auto* field : fields_)
    if (field->name() == name) return field;
  for (const auto& [alias, field] : field_aliases_)
    if (alias == name) return field;
  return nullptr;
}

BaseLink* DataOwner::findLink(std::string_view name) const {
  for (auto* link : links_)
    if (link->name() == name) return link;
  return nullptr;
}

std::vector<std::string> DataOwner::attributeNames() const {
  std::vector<std::string> names;
  for (auto* field : fields_) names.push_back(field->name());
  for (const auto& [alias, field] : field_aliases_) names.push_back(alias);
  for (auto* link : links_) names.push_back(link->name());
  return names;
}

}  // namespace haystack
