#pragma once
// The shared "session" parent command. Several cmd_*.cpp files add subcommands under
// `fesctl session ...`; each calls session_command(root) instead of add_subcommand so
// that whichever registrar runs first creates the parent and the others reuse it.
//
// Header-only on purpose: apps/fesctl/CMakeLists.txt compiles main.cpp,
// command_registry.cpp and cmd_*.cpp only, so a session_command.cpp would not be linked.
#include <CLI/CLI.hpp>

namespace fesctl::app {

/// The existing "session" subcommand of root, or a new one (requiring a subcommand).
inline CLI::App& session_command(CLI::App& root) {
  try {
    return *root.get_subcommand_ptr("session");
  } catch (const CLI::OptionNotFound&) {
    CLI::App* session = root.add_subcommand("session", "Run an experiment procedure");
    session->require_subcommand(1);
    return *session;
  }
}

}  // namespace fesctl::app
