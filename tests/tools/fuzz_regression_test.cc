// The fuzzers' findings kept as regression inputs (tools/fuzz/README.md): every file of
// tests/data/fuzz/<target>/ goes through its target's function (tools/fuzz/fuzz_targets.h), which
// must return: a crash, a sanitizer report (the asan preset), an exception other than a refusal
// or an abort fails the test. Each target's folder also holds a few valid inputs, so that an
// empty folder is an error.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include "tools/fuzz/fuzz_targets.h"

namespace haystack::fuzz {
namespace {

namespace fs = std::filesystem;

const fs::path kDataDir = HAYSTACK_FUZZ_DATA_DIR;

std::vector<std::uint8_t> readBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class FuzzRegression : public ::testing::TestWithParam<Target> {};

TEST_P(FuzzRegression, EveryInputIsReadOrRefused) {
  const fs::path dir = kDataDir / GetParam().name;
  ASSERT_TRUE(fs::is_directory(dir)) << dir << " is missing";
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.is_regular_file()) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  ASSERT_FALSE(files.empty()) << dir << " holds no input";
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    const std::vector<std::uint8_t> bytes = readBytes(file);
    EXPECT_EQ(GetParam().function(bytes.data(), bytes.size()), 0);
  }
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzRegression, ::testing::ValuesIn(targets()),
                         [](const ::testing::TestParamInfo<Target>& param) {
                           return std::string(param.param.name);
                         });

TEST(FuzzRegressionData, EveryFolderIsATarget) {
  std::set<std::string> names;
  for (const Target& t : targets()) names.insert(t.name);
  for (const auto& entry : fs::directory_iterator(kDataDir))
    EXPECT_TRUE(!entry.is_directory() || names.count(entry.path().filename().string()))
        << entry.path() << " is not the folder of a fuzz target";
}

}  // namespace
}  // namespace haystack::fuzz
