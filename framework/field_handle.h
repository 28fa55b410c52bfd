#pragma once

#include <string>
#include <utility>

#include "framework/component.h"
#include "framework/data.h"

namespace haystack {

/// A typed reference to one field of a scene's component, resolved once by its path
/// (Scene::field<T>("/Needle/controller.maxDepth")) for code that edits a scene many times: a
/// planner setting each candidate. set() changes the value; Scene::reinit({&handle.component()})
/// applies it, re-initialising that component and what depends on it.
template <class T>
class FieldHandle {
 public:
  FieldHandle() = default;
  FieldHandle(Data<T>& data, Component& component) : data_(&data), component_(&component) {}

  explicit operator bool() const { return data_ != nullptr; }
  const T& get() const { return data_->value(); }
  void set(T value) { data_->setValue(std::move(value)); }
  Data<T>& data() const { return *data_; }
  /// The component that owns the field (what to pass to Scene::reinit()).
  Component& component() const { return *component_; }

 private:
  Data<T>* data_ = nullptr;
  Component* component_ = nullptr;
};

}  // namespace haystack
