// fesctl: identification, design and real-time control of FES neuroprostheses.
#include <algorithm>
#include <exception>
#include <iostream>
#include <string>

#include "command_registry.hpp"
#include "fesctl/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"fesctl: model-based control of functional electrical stimulation"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "fesctl " + std::string(fesctl::kVersion));
  auto& registry = fesctl::app::command_registry();
  std::sort(registry.begin(), registry.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  for (auto& registration : registry) registration.install(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every command-line error (unknown flag, missing or bad
    // value) exits 1 like any other bad input (README "Exit codes"), not CLI11's 100-114.
    return app.exit(e) == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "fesctl: error: " << e.what() << '\n';
    return 1;
  }
  return fesctl::app::exit_code();
}
