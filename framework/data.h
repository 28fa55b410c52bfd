#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <typeindex>

#include "framework/data_traits.h"
#include "framework/error.h"

namespace haystack {

class DataOwner;

/// A named, typed, documented field of a component (or node): a parameter read from the scene, or
/// an output other components link to. It reads from and prints to the attribute syntax, and can
/// take its value from another object's field (`position="@../loader.position"`).
class BaseData {
 public:
  BaseData(DataOwner* owner, std::string name, std::string unit, std::string help);
  virtual ~BaseData() = default;
  BaseData(const BaseData&) = delete;
  BaseData& operator=(const BaseData&) = delete;

  const std::string& name() const { return name_; }
  /// Physical unit ("Pa", "m", "kg", "1" for dimensionless, "" when not a quantity).
  const std::string& unit() const { return unit_; }
  const std::string& help() const { return help_; }
  virtual const char* typeName() const = 0;
  DataOwner* owner() const { return owner_; }

  /// Parses `text` as this field's value. On failure the value is unchanged and `error` holds a
  /// phrase such as `expected a positive number, got "-3"`.
  bool read(std::string_view text, std::string& error);
  virtual std::string print() const = 0;
  /// The default value, printed.
  const std::string& defaultText() const { return default_text_; }

  /// True once a value was given in the scene, linked, or set from code.
  bool isSet() const { return is_set_; }

  /// Takes the value of `parent` now and whenever pullFromParent() is called (at init, reinit).
  /// With `only_if_set` (SOFA's src="@loader"), the value is taken only when the parent has
  /// one (given, linked or produced); otherwise this field keeps its own.
  void setParent(BaseData* parent, std::string link_text, bool only_if_set = false) {
    parent_ = parent;
    link_text_ = std::move(link_text);
    only_if_parent_set_ = only_if_set;
    if (!only_if_set) is_set_ = true;
  }
  /// Records a link written in a scene (`@../loader.position`), resolved later by the scene.
  void setPendingLink(std::string link_text) {
    parent_ = nullptr;
    link_text_ = std::move(link_text);
    is_set_ = true;
  }
  bool hasPendingLink() const { return !link_text_.empty() && !parent_; }
  BaseData* parent() const { return parent_; }
  /// Leaves this field out of SOFA's `src="@object"` copies (SOFA's setAutoLink(false)): for
  /// inputs such as a loader's transform, which the consumer must not apply a second time.
  void excludeFromSourceLinks() { source_linkable_ = false; }
  bool isSourceLinkable() const { return source_linkable_; }
  const std::string& linkText() const { return link_text_; }
  /// Whether a value of `other`'s type can be copied into this field.
  virtual bool canLinkFrom(const BaseData& other) const = 0;
  /// Copies the parent's value (cheap: values are shared until written). False on type mismatch.
  bool pullFromParent(std::string& error);

  /// Checks the current value against the field's constraints (e.g. positivity).
  virtual bool validate(std::string& error) const = 0;

 protected:
  virtual bool readValue(std::string_view text, std::string& error) = 0;
  virtual bool copyValueFrom(const BaseData& other) = 0;
  void markSet() { is_set_ = true; }
  std::string default_text_;

 private:
  DataOwner* owner_;
  std::string name_;
  std::string unit_;
  std::string help_;
  bool is_set_ = false;
  BaseData* parent_ = nullptr;
  std::string link_text_;
  bool only_if_parent_set_ = false;
  bool source_linkable_ = true;
};

/// A field holding a T. The value is shared copy-on-write, so linked fields and scene instances
/// share large read-only values (meshes) until one of them writes.
template <class T>
class Data : public BaseData {
 public:
  /// Returns an error phrase (`expected a positive number`) when the value is not acceptable.
  using Check = std::function<std::optional<std::string>(const T&)>;

  Data(DataOwner* owner, std::string name, T default_value, std::string unit, std::string help,
       Check check = {})
      : BaseData(owner, std::move(name), std::move(unit), std::move(help)),
        value_(std::make_shared<const T>(std::move(default_value))),
        check_(std::move(check)) {
    default_text_ = print();
  }

  const T& value() const { return *value_; }
  const T& operator*() const { return *value_; }
  const T* operator->() const { return value_.get(); }

  /// Sets the value from code (a planner editing a scene); call reinit() on the owner after.
  void setValue(T value) {
    value_ = std::make_shared<const T>(std::move(value));
    markSet();
  }
  /// Writable access; copies first if the value is shared.
  T& edit() {
    if (value_.use_count() != 1) value_ = std::make_shared<const T>(*value_);
    markSet();
    return const_cast<T&>(*value_);
  }
  /// The shared value itself, for components that keep a reference to read-only data.
  std::shared_ptr<const T> shared() const { return value_; }
  void setShared(std::shared_ptr<const T> value) {
    value_ = std::move(value);
    markSet();
  }

  const char* typeName() const override { return DataTraits<T>::kTypeName; }
  std::string print() const override {
    std::string out;
    DataTraits<T>::print(*value_, out);
    return out;
  }
  bool canLinkFrom(const BaseData& other) const override {
    return dynamic_cast<const Data<T>*>(&other) != nullptr;
  }
  bool validate(std::string& error) const override {
    if (!check_) return true;
    if (auto problem = check_(*value_)) {
      error = *problem;
      return false;
    }
    return true;
  }

 protected:
  bool readValue(std::string_view text, std::string& error) override {
    T parsed{};
    if (!DataTraits<T>::parse(text, parsed, error)) return false;
    if (check_) {
      if (auto problem = check_(parsed)) {
        error = *problem + ", got " + detail::quoted(text);
        return false;
      }
    }
    value_ = std::make_shared<const T>(std::move(parsed));
    return true;
  }
  bool copyValueFrom(const BaseData& other) override {
    const auto* typed = dynamic_cast<const Data<T>*>(&other);
    if (!typed) return false;
    value_ = typed->value_;
    return true;
  }

 private:
  std::shared_ptr<const T> value_;
  Check check_;
};

/// Common checks for Data fields.
namespace check {

std::optional<std::string> positiveNumber(const double& v);
std::optional<std::string> nonNegativeNumber(const double& v);
/// Poisson's ratio of a stable isotropic solid: -1 < nu < 0.5.
std::optional<std::string> poissonRatio(const double& v);
std::optional<std::string> positiveInteger(const int& v);
std::optional<std::string> nonNegativeInteger(const int& v);
std::optional<std::string> positiveIndex(const Index& v);
std::optional<std::string> nonNegativeNumbers(const std::vector<double>& v);
std::optional<std::string> positiveNumbers(const std::vector<double>& v);

}  // namespace check

}  // namespace haystack
