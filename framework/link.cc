#include "framework/link.h"

#include "framework/data_owner.h"

namespace haystack {

BaseLink::BaseLink(DataOwner* owner, std::string name, std::string help)
    : name_(std::move(name)), help_(std::move(help)) {
  if (owner) owner->registerLink(this);
}

}  // namespace haystack
