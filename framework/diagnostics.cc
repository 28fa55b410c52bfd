#include "framework/diagnostics.h"

#include <map>

namespace haystack {

const char* severityName(Severity severity) {
  switch (severity) {
    case Severity::kInfo:
      return "info";
    case Severity::kWarning:
      return "warning";
    case Severity::kError:
      return "error";
  }
  return "?";
}

std::string Diagnostic::format() const {
  std::string out;
  if (!where.file.empty()) {
    out += where.file;
    if (where.line > 0) out += ":" + std::to_string(where.line);
    out += ": ";
  }
  out += severityName(severity);
  out += ": ";
  if (!subject.empty()) out += subject + ": ";
  out += message;
  return out;
}

namespace {

struct ObserverRegistry {
  std::mutex mutex;
  int next_id = 1;
  std::map<int, std::function<void(const Diagnostic&)>> observers;
};

ObserverRegistry& observerRegistry() {
  static ObserverRegistry registry;
  return registry;
}

}  // namespace

int addDiagnosticObserver(std::function<void(const Diagnostic&)> observer) {
  auto& registry = observerRegistry();
  std::lock_guard<std::mutex> lock(registry.mutex);
  const int id = registry.next_id++;
  registry.observers[id] = std::move(observer);
  return id;
}

void removeDiagnosticObserver(int id) {
  auto& registry = observerRegistry();
  std::lock_guard<std::mutex> lock(registry.mutex);
  registry.observers.erase(id);
}

void Diagnostics::report(Diagnostic diagnostic) {
  {
    auto& registry = observerRegistry();
    std::lock_guard<std::mutex> lock(registry.mutex);
    for (auto& [id, observer] : registry.observers) observer(diagnostic);
  }
  std::lock_guard<std::mutex> lock(mutex_);
  if (echo_) echo_(diagnostic);
  messages_.push_back(std::move(diagnostic));
}

void Diagnostics::info(const std::string& message, SourceLocation where) {
  report({Severity::kInfo, std::move(where), "", "", message});
}
void Diagnostics::warning(const std::string& message, SourceLocation where) {
  report({Severity::kWarning, std::move(where), "", "", message});
}
void Diagnostics::error(const std::string& message, SourceLocation where) {
  report({Severity::kError, std::move(where), "", "", message});
}

std::vector<Diagnostic> Diagnostics::messages() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return messages_;
}

int Diagnostics::count(Severity severity) const {
  std::lock_guard<std::mutex> lock(mutex_);
  int n = 0;
  for (const auto& m : messages_) n += (m.severity == severity);
  return n;
}

void Diagnostics::clear() {
  std::lock_guard<std::mutex> lock(mutex_);
  messages_.clear();
}

std::string Diagnostics::formatErrors(int skip) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::string out;
  for (const auto& m : messages_) {
    if (m.severity != Severity::kError) continue;
    if (skip > 0) {
      --skip;
      continue;
    }
    out += m.format();
    out += '\n';
  }
  return out;
}

void Diagnostics::setEcho(std::function<void(const Diagnostic&)> echo) {
  std::lock_guard<std::mutex> lock(mutex_);
  echo_ = std::move(echo);
}

}  // namespace haystack
