#pragma once

#include <cstddef>
#include <string>
#include <type_traits>
#include <vector>

namespace haystack {

class Component;
class DataOwner;

/// A reference from one component to another, written `input="@../dofs"` in a scene, or to
/// several (a MultiLink, SOFA's: `obstacles="@../Ribs/surface @../Spine/surface"`).
/// Resolved after all components exist; a link left empty may be filled by its owner's init()
/// (e.g. a solver finds the linear solver in its node).
class BaseLink {
 public:
  BaseLink(DataOwner* owner, std::string name, std::string help);
  virtual ~BaseLink() = default;
  BaseLink(const BaseLink&) = delete;
  BaseLink& operator=(const BaseLink&) = delete;

  const std::string& name() const { return name_; }
  const std::string& help() const { return help_; }
  /// What kind of component it must point to, in words ("linear solver").
  virtual const char* expected() const = 0;

  /// The path as written, e.g. "@../dofs"; empty when not given.
  const std::string& pathText() const { return path_text_; }
  void setPathText(std::string text) { path_text_ = std::move(text); }
  bool isSet() const { return !path_text_.empty(); }

  /// Whether it takes a whitespace-separated list of paths (a MultiLink) rather than one.
  virtual bool isMultiple() const { return false; }
  /// Points the link at `target` (a MultiLink: appends it); false when the target has the wrong
  /// kind.
  virtual bool setTarget(Component* target) = 0;
  /// Forgets the target(s), before the paths are resolved.
  virtual void clearTargets() = 0;
  /// The target (a MultiLink: the first one), or nullptr.
  virtual Component* target() const = 0;
  /// Every target (a Link: its one target, if any).
  virtual std::vector<Component*> targets() const {
    Component* t = target();
    return t ? std::vector<Component*>{t} : std::vector<Component*>{};
  }

 private:
  std::string name_;
  std::string help_;
  std::string path_text_;
};

template <class T>
class Link : public BaseLink {
 public:
  Link(DataOwner* owner, std::string name, const char* expected, std::string help)
      : BaseLink(owner, std::move(name), std::move(help)), expected_(expected) {}

  const char* expected() const override { return expected_; }
  bool setTarget(Component* target) override {
    if (!target) {
      target_ = nullptr;
      return true;
    }
    T* typed = dynamic_cast<T*>(target);
    if (!typed) return false;
    target_ = typed;
    return true;
  }
  void clearTargets() override { target_ = nullptr; }
  Component* target() const override;
  T* get() const { return target_; }
  T* operator->() const { return target_; }
  explicit operator bool() const { return target_ != nullptr; }
  void set(T* target) { target_ = target; }

 private:
  const char* expected_;
  T* target_ = nullptr;
};

/// Links to any number of components of one kind, written as whitespace-separated paths:
/// `obstacles="@../Ribs/surface @/Spine/surface"`, each resolved as a Link's, in order.
template <class T>
class MultiLink : public BaseLink {
 public:
  MultiLink(DataOwner* owner, std::string name, const char* expected, std::string help)
      : BaseLink(owner, std::move(name), std::move(help)), expected_(expected) {}

  const char* expected() const override { return expected_; }
  bool isMultiple() const override { return true; }
  bool setTarget(Component* target) override {
    T* typed = dynamic_cast<T*>(target);
    if (!typed) return false;
    targets_.push_back(typed);
    return true;
  }
  void clearTargets() override { targets_.clear(); }
  Component* target() const override;
  std::vector<Component*> targets() const override;

  std::size_t size() const { return targets_.size(); }
  bool empty() const { return targets_.empty(); }
  T* operator[](std::size_t i) const { return targets_[i]; }
  auto begin() const { return targets_.begin(); }
  auto end() const { return targets_.end(); }

 private:
  const char* expected_;
  std::vector<T*> targets_;
};

}  // namespace haystack

#include "framework/component.h"

template <class T>
haystack::Component* haystack::Link<T>::target() const {
  // T may be an interface that components implement beside Component.
  if constexpr (std::is_base_of_v<haystack::Component, T>) {
    return target_;
  } else {
    return dynamic_cast<haystack::Component*>(target_);
  }
}

template <class T>
std::vector<haystack::Component*> haystack::MultiLink<T>::targets() const {
  std::vector<haystack::Component*> out;
  for (T* t : targets_) {
    if constexpr (std::is_base_of_v<haystack::Component, T>) {
      out.push_back(t);
    } else {
      out.push_back(dynamic_cast<haystack::Component*>(t));
    }
  }
  return out;
}

template <class T>
haystack::Component* haystack::MultiLink<T>::target() const {
  if (targets_.empty()) return nullptr;
  if constexpr (std::is_base_of_v<haystack::Component, T>) {
    return targets_.front();
  } else {
    return dynamic_cast<haystack::Component*>(targets_.front());
  }
}
