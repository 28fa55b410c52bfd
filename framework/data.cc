#include "framework/data.h"

#include "framework/data_owner.h"

namespace haystack {

BaseData::BaseData(DataOwner* owner, std::string name, std::string unit, std::string help)
    : owner_(owner), name_(std::move(name)), unit_(std::move(unit)), help_(std::move(help)) {
  if (owner_) owner_->registerData(this);
}

bool BaseData::read(std::string_view text, std::string& error) {
  if (!readValue(text, error)) return false;
  is_set_ = true;
  return true;
}

bool BaseData::pullFromParent(std::string& error) {
  if (!parent_) return true;
  if (only_if_parent_set_ && !parent_->isSet()) return true;
  if (!copyValueFrom(*parent_)) {
    error = "cannot take a " + std::string(typeName()) + " from " + link_text_ + ", which is a " +
            parent_->typeName();
    return false;
  }
  is_set_ = true;
  return true;
}

namespace check {

std::optional<std::string> positiveNumber(const double& v) {
  if (v > 0) return std::nullopt;
  return "expected a positive number";
}

std::optional<std::string> nonNegativeNumber(const double& v) {
  if (v >= 0) return std::nullopt;
  return "expected a non-negative number";
}

std::optional<std::string> poissonRatio(const double& v) {
  if (v > -1.0 && v < 0.5) return std::nullopt;
  return "expected a Poisson ratio in (-1, 0.5)";
}

std::optional<std::string> positiveInteger(const int& v) {
  if (v > 0) return std::nullopt;
  return "expected a positive integer";
}

std::optional<std::string> nonNegativeInteger(const int& v) {
  if (v >= 0) return std::nullopt;
  return "expected an integer >= 0";
}

std::optional<std::string> positiveIndex(const Index& v) {
  if (v > 0) return std::nullopt;
  return "expected a positive integer";
}

std::optional<std::string> nonNegativeNumbers(const std::vector<double>& v) {
  for (double x : v)
    if (!(x >= 0)) return "expected non-negative numbers";
  return std::nullopt;
}

std::optional<std::string> positiveNumbers(const std::vector<double>& v) {
  for (double x : v)
    if (!(x > 0)) return "expected positive numbers";
  return std::nullopt;
}

}  // namespace check
}  // namespace haystack
