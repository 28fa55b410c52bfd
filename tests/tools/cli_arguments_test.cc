// Bad command lines: each case of the table must exit with its status (2 for a usage error, 1
// for input that parses but cannot be used) and print its message, without crashing.

#include <gtest/gtest.h>

#include <string>

#include "tests/test_support.h"

namespace haystack {
namespace {

struct BadArguments {
  const char* arguments;  // after `haystack`; {ds1} is DS1's scene
  int exit_code;
  const char* message;  // a part of the output
};

const std::string kDs1 = std::string(HAYSTACK_SCENES_DIR) + "/datasets/DS1/DS1.scn";

class CliArgumentsTest : public ::testing::TestWithParam<BadArguments> {};

TEST_P(CliArgumentsTest, ExitsWithItsStatusAndMessage) {
  std::string arguments = GetParam().arguments;
  if (const auto at = arguments.find("{ds1}"); at != std::string::npos)
    arguments.replace(at, 5, kDs1);
  const auto r = testing::runCommand(testing::haystackBinary() + " " + arguments);
  EXPECT_EQ(r.exit_code, GetParam().exit_code) << arguments << "\n" << r.output;
  EXPECT_NE(r.output.find(GetParam().message), std::string::npos) << arguments << "\n" << r.output;
}

INSTANTIATE_TEST_SUITE_P(
    Corpus, CliArgumentsTest,
    ::testing::Values(
        BadArguments{"", 2, "A subcommand is required"},
        BadArguments{"frobnicate", 2,
                     "haystack: unknown command \"frobnicate\"; the commands are run, list, "},
        BadArguments{"run", 2, "scene is required"},
        BadArguments{"run /nonexistent/scene.scn", 2,
                     "File does not exist: /nonexistent/scene.scn"},
        BadArguments{"run {ds1} --steps abc", 2, "--steps: expected a number >= 0, got \"abc\""},
        BadArguments{"run {ds1} --steps -3", 2, "--steps: expected a number >= 0, got \"-3\""},
        BadArguments{"run {ds1} --dt 0", 2, "--dt: expected a number > 0, got \"0\""},
        BadArguments{"run {ds1} --dt nan", 2, "--dt: expected a number > 0, got \"nan\""},
        BadArguments{"run {ds1} --steps 1 --lcm http://example.com", 1,
                     "malformed LCM URL: unknown provider \"http\""},
        BadArguments{"run {ds1} --steps 1 --export-vtk /proc/no/such/folder", 1,
                     "--export-vtk: cannot create \"/proc/no/such/folder\""},
        BadArguments{"run {ds1} --no-such-option", 2, "--no-such-option"},
        BadArguments{"plan /nonexistent/scene.scn", 2, "File does not exist"},
        BadArguments{"plan {ds1} --method foo", 2, "--method: foo not in {static,hst,dh,ex}"},
        BadArguments{"scene build", 2, "--skin is required"},
        BadArguments{"replay /nonexistent/run.log", 2, "File does not exist"},
        BadArguments{"describe NoSuchComponent", 1, "NoSuchComponent"}));

}  // namespace
}  // namespace haystack
