#include <cstdlib>
#include <string>
#include <vector>

#include "tools/haystack/commands.h"

namespace haystack::tools {

namespace {

std::vector<std::string>& dataPathFolders() {
  static std::vector<std::string> folders;
  return folders;
}

}  // namespace

void addDataPathOption(CLI::App* command) {
  command
      ->add_option("--data-path", dataPathFolders(),
                   "a folder of SOFA's data repository (SOFA's share/ folder): a scene's relative "
                   "file names are looked for there after the scene's folder and the working "
                   "directory; repeatable, before $SOFA_DATA_PATH")
      ->check(CLI::ExistingDirectory);
}

void applyDataPath() {
  if (dataPathFolders().empty()) return;
  std::string joined;
  for (const auto& folder : dataPathFolders()) joined += (joined.empty() ? "" : ":") + folder;
  if (const char* old = std::getenv("SOFA_DATA_PATH"); old && *old)
    joined += std::string(":") + old;
  setenv("SOFA_DATA_PATH", joined.c_str(), 1);
}

}  // namespace haystack::tools
