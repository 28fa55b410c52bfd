#pragma once

#include <any>
#include <cstddef>
#include <string>
#include <typeinfo>
#include <utility>
#include <vector>

#include "framework/error.h"

namespace haystack {

/// A copy of one component's mutable state (Component::saveState), read back in the order it was
/// written (Component::restoreState). Values are copied in, so an archive stays valid whatever
/// the component does next, and may be restored into another instance of the same scene.
class StateArchive {
 public:
  template <class T>
  void save(const T& value) {
    values_.emplace_back(value);
  }
  /// Reads the next value into `value`; it must have been saved with the same type.
  template <class T>
  void restore(T& value) const {
    HAYSTACK_ASSERT(cursor_ < values_.size(), "restoring more values than were saved");
    const T* stored = std::any_cast<T>(&values_[cursor_]);
    HAYSTACK_ASSERT(stored != nullptr, std::string("restoring a saved value as another type (") +
                                           typeid(T).name() + ")");
    ++cursor_;
    value = *stored;
  }
  /// Rewinds for another restore.
  void rewind() const { cursor_ = 0; }
  bool empty() const { return values_.empty(); }
  std::size_t size() const { return values_.size(); }

 private:
  std::vector<std::any> values_;
  mutable std::size_t cursor_ = 0;
};

}  // namespace haystack
