#include "tests/test_support.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "components/register_components.h"
#include "plugins/lcm/register_lcm.h"
#include "plugins/planning/register_planning.h"

namespace haystack::testing {

const Factory& testFactory() {
  static const Factory factory = [] {
    Factory f;
    components::registerAllComponents(f);
    planning::registerPlanningComponents(f);
    lcmio::registerLcmComponents(f);
    return f;
  }();
  return factory;
}

void DiagnosticsTest::SetUp() {
  observer_ = addDiagnosticObserver([this](const Diagnostic& d) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!expecting_errors_) seen_.push_back(d);
  });
}

void DiagnosticsTest::TearDown() {
  removeDiagnosticObserver(observer_);
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<bool> matched(expected_.size(), false);
  for (const auto& d : seen_) {
    if (d.severity == Severity::kInfo) continue;
    const std::string text = d.format();
    bool expected = false;
    for (std::size_t i = 0; i < expected_.size(); ++i) {
      if (std::regex_search(text, std::regex(expected_[i]))) {
        matched[i] = true;
        expected = true;
      }
    }
    if (!expected) ADD_FAILURE() << "unexpected diagnostic: " << text;
  }
  for (std::size_t i = 0; i < expected_.size(); ++i)
    if (!matched[i]) ADD_FAILURE() << "expected diagnostic did not occur: " << expected_[i];
}

void DiagnosticsTest::expectDiagnostic(const std::string& pattern) {
  std::lock_guard<std::mutex> lock(mutex_);
  expected_.push_back(pattern);
}

std::vector<Diagnostic> DiagnosticsTest::seen() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return seen_;
}

std::unique_ptr<Scene> DiagnosticsTest::loadText(const std::string& xml, const std::string& label) {
  return instantiateScene(parseSceneText(xml, label), testFactory());
}

namespace {

template <class Load>
std::string errorOf(Load load) {
  try {
    load();
  } catch (const SceneError& e) {
    return e.what();
  } catch (const InputError& e) {
    return std::string("InputError: ") + e.what();
  }
  return "(no error)";
}

}  // namespace

std::string DiagnosticsTest::loadError(const std::string& xml, const std::string& label) {
  return expectingErrors([&] { instantiateScene(parseSceneText(xml, label), testFactory()); });
}

std::unique_ptr<Scene> DiagnosticsTest::load(const SceneGraphBuilder& scene,
                                             const std::string& label) {
  return instantiateScene(scene.description(label), testFactory());
}

std::string DiagnosticsTest::loadError(const SceneGraphBuilder& scene, const std::string& label) {
  return expectingErrors([&] { instantiateScene(scene.description(label), testFactory()); });
}

std::string DiagnosticsTest::loadFileError(const std::string& path) {
  return expectingErrors([&] { loadScene(path, testFactory()); });
}

std::string DiagnosticsTest::expectingErrors(const std::function<void()>& load) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    expecting_errors_ = true;
  }
  const std::string text = errorOf(load);
  std::lock_guard<std::mutex> lock(mutex_);
  expecting_errors_ = false;
  return text;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

int lineOf(const std::string& text, const std::string& what) {
  const std::size_t at = text.find(what);
  EXPECT_NE(at, std::string::npos) << "no \"" << what << "\" in the text";
  if (at == std::string::npos) return 0;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + long(at), '\n'));
}

CommandResult runCommand(const std::string& command) {
  CommandResult result;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return result;
  std::array<char, 4096> buffer;
  std::size_t n;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    result.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

std::string haystackBinary() { return HAYSTACK_BINARY; }

std::string scratchDir(const std::string& name) {
  namespace fs = std::filesystem;
  // Under the system's temporary folder, so a test run from anywhere leaves the tree clean, and
  // named after the running test and process: CTest runs tests of one suite in parallel.
  std::string unique = name;
  if (const auto* info = ::testing::UnitTest::GetInstance()->current_test_info()) {
    unique += std::string("-") + info->test_suite_name() + "." + info->name();
    for (char& c : unique)
      if (c == '/') c = '_';
  }
  unique += "-" + std::to_string(getpid());
  const fs::path dir = fs::temp_directory_path() / "haystack-tests" / unique;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

}  // namespace haystack::testing
