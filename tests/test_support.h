#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <mutex>
#include <regex>
#include <string>
#include <vector>

#include "components/register_components.h"
#include "framework/diagnostics.h"
#include "framework/scene_graph_builder.h"
#include "framework/scene_loader.h"

namespace haystack::testing {

/// What a test puts into a node of a scene it builds (solvers, child nodes...), given to a
/// helper that writes the rest of the scene.
using NodeContent = std::function<void(SceneNodeBuilder&)>;

/// A fixture that fails a test on any warning or error that the test did not declare with
/// expectDiagnostic() (information messages are allowed). It sees every diagnostic of every
/// scene in the process, from any thread.
class DiagnosticsTest : public ::testing::Test {
 protected:
  void SetUp() override;
  void TearDown() override;

  /// Declares that a warning or error whose formatted text matches `pattern` (a regex searched
  /// in the text) is expected; the test fails if it does not occur.
  void expectDiagnostic(const std::string& pattern);
  /// Everything seen so far.
  std::vector<Diagnostic> seen() const;

  /// Parses scene text and builds it with the default factory (init included).
  std::unique_ptr<Scene> loadText(const std::string& xml, const std::string& label = "test.scn");
  /// Loads a scene that must fail; returns the error text (what() of the exception, prefixed
  /// "InputError: " for file and XML errors, or "(no error)"). Diagnostics of this load are
  /// expected, so they do not fail the test.
  std::string loadError(const std::string& xml, const std::string& label = "bad.scn");
  std::string loadFileError(const std::string& path);
  /// The same two for a scene built in code: instantiated from its element tree (the line
  /// numbers in messages are those of scene.xml()).
  std::unique_ptr<Scene> load(const SceneGraphBuilder& scene,
                              const std::string& label = "test.scn");
  std::string loadError(const SceneGraphBuilder& scene, const std::string& label = "bad.scn");

 private:
  /// Runs a load that must fail, its diagnostics expected; returns the error as loadError does.
  std::string expectingErrors(const std::function<void()>& load);
  int observer_ = 0;
  mutable std::mutex mutex_;
  std::vector<Diagnostic> seen_;
  std::vector<std::string> expected_;
  bool expecting_errors_ = false;
};

/// The factory tests load scenes with, as the `haystack` program builds its own: the core
/// components and the plugins' (planning, LCM; made once, read-only after).
const Factory& testFactory();

/// Reads a whole file.
std::string readFile(const std::string& path);

/// The 1-based number of the first line of `text` holding `what` (the line a message about it
/// names); 0, and a test failure, when no line does.
int lineOf(const std::string& text, const std::string& what);

/// Runs a shell command; returns its exit status and its stdout+stderr.
struct CommandResult {
  int exit_code = -1;
  std::string output;
};
CommandResult runCommand(const std::string& command);

/// Path of the `haystack` executable.
std::string haystackBinary();
/// A fresh empty folder for the test's files, under the temporary folder (emptied by the next
/// run of the same test).
std::string scratchDir(const std::string& name);

}  // namespace haystack::testing
