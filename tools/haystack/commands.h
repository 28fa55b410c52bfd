#pragma once

#include <memory>

#include <CLI/CLI.hpp>

#include "framework/factory.h"

namespace haystack::tools {

/// A subcommand: it declares its options on `app` when added, and runs when chosen, returning
/// the program's exit code (0 success, 1 bad input or failed run, 2 usage error).
struct Command {
  virtual ~Command() = default;
  virtual int run() = 0;
  CLI::App* app = nullptr;
  /// The components scenes can use: the core components and the plugins', built by main().
  const Factory* factory = nullptr;
};

/// Option checks saying what is wanted (CLI11's NonNegativeNumber and PositiveNumber print their
/// range up to 1.8e308): "expected a number >= 0, got \"abc\"".
extern const CLI::Validator kNonNegativeNumber;
extern const CLI::Validator kPositiveNumber;

/// `--data-path DIR` (repeatable) on a command that loads scenes: SOFA's data repository, where a
/// scene's relative file names ("mesh/dragon.obj") are looked for after the scene's folder and the
/// working directory, before $SOFA_DATA_PATH's folders.
void addDataPathOption(CLI::App* command);
/// Puts the folders given with --data-path in front of $SOFA_DATA_PATH (after parsing).
void applyDataPath();

std::unique_ptr<Command> addRunCommand(CLI::App& app);
std::unique_ptr<Command> addListCommand(CLI::App& app);
std::unique_ptr<Command> addDescribeCommand(CLI::App& app);
std::unique_ptr<Command> addMeshCommand(CLI::App& app);
std::unique_ptr<Command> addBenchCommand(CLI::App& app);
std::unique_ptr<Command> addPhantomCommand(CLI::App& app);
std::unique_ptr<Command> addPictureCommand(CLI::App& app);
std::unique_ptr<Command> addSceneCommand(CLI::App& app);
std::unique_ptr<Command> addPlanCommand(CLI::App& app);
std::unique_ptr<Command> addMonitorCommand(CLI::App& app);
std::unique_ptr<Command> addReplayCommand(CLI::App& app);

}  // namespace haystack::tools
