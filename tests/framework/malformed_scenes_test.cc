// Every scene under tests/data/malformed/ must fail to load with the message its first line
// declares (`<!-- expect: {file}:LINE: error: ... -->`, several joined by " || "), both through
// the library and through `haystack run`, which must exit non-zero without crashing.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "tests/test_support.h"

namespace haystack {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> malformedScenes() {
  std::vector<std::string> files;
  for (const auto& entry :
       fs::directory_iterator(std::string(HAYSTACK_TEST_DATA_DIR) + "/malformed"))
    if (entry.path().extension() == ".scn" || entry.path().extension() == ".xml")
      files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

std::string replaceAll(std::string text, const std::string& what, const std::string& with) {
  for (std::size_t pos = 0; (pos = text.find(what, pos)) != std::string::npos; pos += with.size())
    text.replace(pos, what.size(), with);
  return text;
}

/// The messages declared on the first line of a malformed scene, with {file} and {dir} filled in.
std::vector<std::string> expectedMessages(const std::string& path) {
  const std::string content = testing::readFile(path);
  const std::string first_line = content.substr(0, content.find('\n'));
  std::vector<std::string> messages;
  const std::string open = "<!-- ", close = " -->";
  if (first_line.rfind(open, 0) != 0 || first_line.size() < open.size() + close.size())
    return messages;
  std::string body = first_line.substr(open.size(), first_line.size() - open.size() - close.size());
  std::size_t start = 0;
  while (true) {
    const std::size_t bar = body.find(" || ", start);
    std::string item =
        body.substr(start, bar == std::string::npos ? std::string::npos : bar - start);
    if (item.rfind("expect: ", 0) == 0) item = item.substr(8);
    item = replaceAll(item, "{file}", path);
    item = replaceAll(item, "{dir}", fs::path(path).parent_path().string());
    messages.push_back(item);
    if (bar == std::string::npos) break;
    start = bar + 4;
  }
  return messages;
}

class MalformedScenesTest : public testing::DiagnosticsTest {};

TEST_F(MalformedScenesTest, ThereAreManyAndEachDeclaresItsMessage) {
  const auto files = malformedScenes();
  EXPECT_GE(files.size(), 25u);
  for (const auto& file : files) EXPECT_FALSE(expectedMessages(file).empty()) << file;
}

TEST_F(MalformedScenesTest, LibraryReportsTheDeclaredMessages) {
  for (const auto& file : malformedScenes()) {
    const std::string error = loadFileError(file);
    for (const auto& message : expectedMessages(file))
      EXPECT_NE(error.find(message), std::string::npos)
          << "scene " << file << "\n  expected: " << message << "\n  got:      " << error;
  }
}

TEST_F(MalformedScenesTest, HaystackRunExitsNonZeroWithTheMessage) {
  for (const auto& file : malformedScenes()) {
    const auto result =
        testing::runCommand(testing::haystackBinary() + " run '" + file + "' --steps 2 --quiet");
    EXPECT_EQ(result.exit_code, 1) << file << "\n" << result.output;
    for (const auto& message : expectedMessages(file))
      EXPECT_NE(result.output.find(message), std::string::npos)
          << "scene " << file << "\n  expected: " << message << "\n  got:      " << result.output;
  }
}

}  // namespace
}  // namespace haystack
