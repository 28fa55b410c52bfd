#pragma once

#include <functional>
#include <mutex>
#include <string>
#include <vector>

namespace haystack {

enum class Severity { kInfo, kWarning, kError };

const char* severityName(Severity severity);

/// Where something was written by the user: a file and a 1-based line (0 when unknown).
struct SourceLocation {
  std::string file;
  int line = 0;
};

/// One message about a scene, a component or a file.
struct Diagnostic {
  Severity severity = Severity::kInfo;
  SourceLocation where;
  /// The object it is about, as users name it: `TetrahedronFEMForceField 'FEM'` (may be empty).
  std::string subject;
  /// Its path in the scene graph, `/Liver/FEM` (may be empty).
  std::string path;
  std::string message;

  /// `scene.xml:42: error: TetrahedronFEMForceField 'FEM': attribute 'youngModulus': ...`
  std::string format() const;
};

/// A thread-safe collection of diagnostics, one per scene (or per load).
/// Every report is also passed to the process-wide observers (see addDiagnosticObserver), which is
/// how test fixtures see every diagnostic of every scene.
class Diagnostics {
 public:
  void report(Diagnostic diagnostic);
  void info(const std::string& message, SourceLocation where = {});
  void warning(const std::string& message, SourceLocation where = {});
  void error(const std::string& message, SourceLocation where = {});

  std::vector<Diagnostic> messages() const;
  /// Forgets the messages kept so far (a scene instance reused for many runs); observers and
  /// the echo have seen them already.
  void clear();
  int count(Severity severity) const;
  int errorCount() const { return count(Severity::kError); }
  /// All error messages, formatted, one per line; with `skip`, all but the first `skip` errors.
  std::string formatErrors(int skip = 0) const;

  /// Called for each report as it arrives (e.g. to print it); may be empty.
  void setEcho(std::function<void(const Diagnostic&)> echo);

 private:
  mutable std::mutex mutex_;
  std::vector<Diagnostic> messages_;
  std::function<void(const Diagnostic&)> echo_;
};

/// Process-wide observers of all diagnostics; returns an id for removeDiagnosticObserver.
int addDiagnosticObserver(std::function<void(const Diagnostic&)> observer);
void removeDiagnosticObserver(int id);

}  // namespace haystack
