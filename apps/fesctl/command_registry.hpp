#pragma once
// Each apps/fesctl/cmd_*.cpp file registers its subcommands here through a static
// CommandRegistrar, so that adding a command never edits main.cpp.
//
//   static fesctl::app::CommandRegistrar reg{"model", [](CLI::App& root) {
//     auto* model = root.add_subcommand("model", "Discrete transfer-function models");
//     ...
//   }};
//
// A command callback returns the process exit code through fesctl::app::set_exit_code().
#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace fesctl::app {

using CommandInstaller = std::function<void(CLI::App& root)>;

struct CommandRegistration {
  std::string name;
  CommandInstaller install;
};

/// All registrations, sorted by name when installed.
std::vector<CommandRegistration>& command_registry();

struct CommandRegistrar {
  CommandRegistrar(std::string name, CommandInstaller install);
};

/// Exit code reported by main() after the selected command ran (default 0).
void set_exit_code(int code);
int exit_code();

}  // namespace fesctl::app
