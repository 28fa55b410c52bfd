// `haystack`: the command line of the Haystack simulation framework and needle planner.

#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "components/register_components.h"
#include "plugins/lcm/register_lcm.h"
#include "plugins/planning/register_planning.h"
#include "tools/haystack/commands.h"

int main(int argc, char** argv) {
  CLI::App app{
      "Haystack: SOFA-style soft-tissue and needle simulation, and deformable needle "
      "trajectory planning.\nRun `haystack COMMAND --help` for the options of each command.",
      "haystack"};
  app.require_subcommand(1);

  std::vector<std::unique_ptr<haystack::tools::Command>> commands;
  commands.push_back(haystack::tools::addRunCommand(app));
  commands.push_back(haystack::tools::addListCommand(app));
  commands.push_back(haystack::tools::addDescribeCommand(app));
  commands.push_back(haystack::tools::addMeshCommand(app));
  commands.push_back(haystack::tools::addBenchCommand(app));
  commands.push_back(haystack::tools::addPhantomCommand(app));
  commands.push_back(haystack::tools::addPictureCommand(app));
  commands.push_back(haystack::tools::addSceneCommand(app));
  commands.push_back(haystack::tools::addPlanCommand(app));
  commands.push_back(haystack::tools::addMonitorCommand(app));
  commands.push_back(haystack::tools::addReplayCommand(app));
  // The components scenes can use: the core ones and the plugins' (planning, LCM).
  haystack::Factory factory;
  haystack::components::registerAllComponents(factory);
  haystack::planning::registerPlanningComponents(factory);
  haystack::lcmio::registerLcmComponents(factory);
  for (auto& command : commands) command->factory = &factory;
  // CLI11 says "A subcommand is required" for a misspelt one: name it and the commands there are.
  if (argc > 1 && argv[1][0] != '-') {
    std::string names;
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
      known |= sub->get_name() == argv[1];
      names += (names.empty() ? "" : ", ") + sub->get_name();
    }
    if (!known) {
      std::cerr << "haystack: unknown command \"" << argv[1] << "\"; the commands are " << names
                << " (haystack --help)\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help prints and succeeds; any usage error exits with 2.
    return app.exit(e) == 0 ? 0 : 2;
  }
  haystack::tools::applyDataPath();
  for (auto& command : commands)
    if (command->app->parsed()) return command->run();
  return 2;
}
