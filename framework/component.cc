#include "framework/component.h"

#include <filesystem>

#include "framework/node.h"

namespace haystack {

Component::Component() = default;
Component::~Component() = default;

std::string Component::describe() const {
  std::string out = class_name_.empty() ? std::string("component") : class_name_;
  if (!name_.empty()) out += " '" + name_ + "'";
  return out;
}

std::string Component::path() const {
  if (!node_) return name_;
  std::string base = node_->path();
  if (base != "/") base += "/";
  return base + name_;
}

void Component::report(Severity severity, const std::string& message) const {
  if (severity == Severity::kError) ++error_count_;
  Diagnostic d{severity, source(), describe(), path(), message};
  if (node_) {
    node_->diagnostics().report(std::move(d));
  } else {
    Diagnostics orphan;
    orphan.report(std::move(d));
  }
}

void Component::error(const std::string& message) const { report(Severity::kError, message); }
void Component::error(const BaseData& field, const std::string& message) const {
  report(Severity::kError, "attribute '" + field.name() + "': " + message);
}
void Component::error(const BaseLink& link, const std::string& message) const {
  report(Severity::kError, "attribute '" + link.name() + "': " + message);
}
void Component::warning(const std::string& message) const { report(Severity::kWarning, message); }
void Component::info(const std::string& message) const { report(Severity::kInfo, message); }

std::string Component::findInputFile(const Data<std::string>& field,
                                     const std::string& kind) const {
  namespace fs = std::filesystem;
  const std::string& given = *field;
  const std::string path = node() ? node()->resolveFile(given) : given;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) {
    std::string where;
    if (fs::path(given).is_relative()) {
      const std::string scene = node() ? node()->sceneFile() : std::string();
      where = " (looked in ";
      const fs::path folder = fs::path(scene).parent_path();
      if (!scene.empty() && !folder.empty())
        where += fs::absolute(folder, ec).lexically_normal().string() + " and in ";
      where += "the working directory " + fs::current_path(ec).string();
      const auto data_path = sofaDataPath();
      if (data_path.empty()) {
        where += "; no SOFA_DATA_PATH or --data-path";
      } else {
        where += " and in SOFA's data path";
        for (const auto& data_folder : data_path) where += " " + data_folder;
      }
      where += ")";
    }
    error(field, "cannot find the " + kind + " file \"" + given + "\"" + where);
    return "";
  }
  if (fs::is_directory(status)) {
    error(field, "\"" + path + "\" is a directory, expected a " + kind + " file");
    return "";
  }
  return path;
}

}  // namespace haystack
