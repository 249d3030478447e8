// fesctl: identification, design and real-time control of FES neuroprostheses.
#include <algorithm>
#include <exception>
#include <iostream>

#include "command_registry.hpp"

int main(int argc, char** argv) {
  CLI::App app{"fesctl: model-based control of functional electrical stimulation"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "fesctl 0.1.0");
  auto& registry = fesctl::app::command_registry();
  std::sort(registry.begin(), registry.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  for (auto& registration : registry) registration.install(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "fesctl: error: " << e.what() << '\n';
    return 1;
  }
  return fesctl::app::exit_code();
}
