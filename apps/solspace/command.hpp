#pragma once
// Each subcommand lives in its own cmd_*.cpp and registers itself with
// SOLSPACE_COMMAND. main.cpp builds the CLI11 app from the registered list.
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace solspace::cli {

// Adds the subcommand's options to `sub` and returns the action to run when
// it is selected. The action returns the exit code.
using CommandSetup = std::function<std::function<int()>(CLI::App& sub)>;

struct CommandInfo {
  std::string name;
  std::string description;
  int order;  // position in --help
  CommandSetup setup;
};

std::vector<CommandInfo>& commands();
bool register_command(CommandInfo info);

}  // namespace solspace::cli

#define SOLSPACE_CONCAT_INNER(a, b) a##b
#define SOLSPACE_CONCAT(a, b) SOLSPACE_CONCAT_INNER(a, b)
#define SOLSPACE_COMMAND(...) \
  static const bool SOLSPACE_CONCAT(solspace_command_registered_, __LINE__) = ::solspace::cli::register_command(__VA_ARGS__)
