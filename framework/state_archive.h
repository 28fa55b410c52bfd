#pragma once

#include <any>
#include <cstddef>
#include <memory>
#include <string>
#include <type_traits>
#include <typeinfo>
#include <utility>
#include <vector>

#include "framework/error.h"

namespace haystack {

namespace detail {

template <class T>
struct IsStdVector : std::false_type {};
template <class T, class A>
struct IsStdVector<std::vector<T, A>> : std::true_type {};

/// Bytes a saved value holds (an estimate for reports: the payload of vectors and dense Eigen
/// objects, sizeof otherwise; what a shared_ptr points to is shared, not copied, so not counted).
template <class T>
std::size_t payloadBytes(const T& value) {
  if constexpr (IsStdVector<T>::value) {
    using Element = typename T::value_type;
    if constexpr (std::is_trivially_copyable_v<Element>) {
      return sizeof(T) + value.size() * sizeof(Element);
    } else {
      std::size_t bytes = sizeof(T);
      for (const auto& element : value) bytes += payloadBytes(element);
      return bytes;
    }
  } else if constexpr (requires {
                         typename T::Scalar;
                         T::SizeAtCompileTime;
                       }) {
    if constexpr (T::SizeAtCompileTime < 0) {  // dynamic: the payload is on the heap
      return sizeof(T) + static_cast<std::size_t>(value.size()) * sizeof(typename T::Scalar);
    } else {
      return sizeof(T);
    }
  } else {
    return sizeof(T);
  }
}

}  // namespace detail

/// A copy of one component's mutable state (Component::saveState), read back in the order it was
/// written (Component::restoreState). Values are copied in, so an archive stays valid whatever
/// the component does next, and may be restored into another instance of the same scene.
///
/// Copying an archive is cheap: the copies share the saved values (immutable once saved; a
/// save() into a shared archive copies them first) and each has its own read position, so one
/// archive may be restored into several scenes on several threads at once, each through its own
/// copy (Scene::restoreState does so).
class StateArchive {
 public:
  template <class T>
  void save(const T& value) {
    if (!values_) {
      values_ = std::make_shared<std::vector<std::any>>();
    } else if (values_.use_count() > 1) {
      values_ = std::make_shared<std::vector<std::any>>(*values_);
    }
    values_->emplace_back(value);
    bytes_ += detail::payloadBytes(value);
  }
  /// Reads the next value into `value`; it must have been saved with the same type.
  template <class T>
  void restore(T& value) const {
    HAYSTACK_ASSERT(values_ && cursor_ < values_->size(), "restoring more values than were saved");
    const T* stored = std::any_cast<T>(&(*values_)[cursor_]);
    HAYSTACK_ASSERT(stored != nullptr, std::string("restoring a saved value as another type (") +
                                           typeid(T).name() + ")");
    ++cursor_;
    value = *stored;
  }
  /// The next value, returned (for types without a default constructor).
  template <class T>
  T restored() const {
    HAYSTACK_ASSERT(values_ && cursor_ < values_->size(), "restoring more values than were saved");
    const T* stored = std::any_cast<T>(&(*values_)[cursor_]);
    HAYSTACK_ASSERT(stored != nullptr, std::string("restoring a saved value as another type (") +
                                           typeid(T).name() + ")");
    ++cursor_;
    return *stored;
  }
  /// Rewinds for another restore.
  void rewind() const { cursor_ = 0; }
  /// Whether every saved value was read (a component's restoreState read what it saved).
  bool atEnd() const { return cursor_ == size(); }
  bool empty() const { return size() == 0; }
  std::size_t size() const { return values_ ? values_->size() : 0; }
  /// Bytes copied into this archive by save() (estimate: see detail::payloadBytes).
  std::size_t bytes() const { return bytes_; }

 private:
  std::shared_ptr<std::vector<std::any>> values_;
  std::size_t bytes_ = 0;
  mutable std::size_t cursor_ = 0;
};

}  // namespace haystack
