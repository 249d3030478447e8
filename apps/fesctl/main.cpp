// fesctl: identification, design and real-time control of FES neuroprostheses.
#include <algorithm>
#include <exception>
#include <iostream>
#include <new>
#include <stdexcept>
#include <string>

#include "command_registry.hpp"
#include "fesctl/version.hpp"

namespace {

// CLI11 reports an unknown subcommand as "A subcommand is required"; name the word instead.
// Walks the words that select subcommands; returns "" when every one of them exists.
std::string unknown_subcommand(CLI::App& root, int argc, char** argv) {
  CLI::App* app = &root;
  std::string path = "fesctl";
  for (int i = 1; i < argc && argv[i][0] != '-'; ++i) {
    const std::string word = argv[i];
    if (app->get_require_subcommand_min() == 0) return {};  // positional arguments from here on
    CLI::App* next = nullptr;
    std::string known;
    for (CLI::App* sub : app->get_subcommands([](CLI::App*) { return true; })) {
      if (sub->check_name(word)) next = sub;
      known += (known.empty() ? "" : ", ") + sub->get_name();
    }
    if (next == nullptr) return "'" + word + "' is not a command of '" + path + "' (commands: " + known + ")";
    app = next;
    path += " " + word;
  }
  return {};
}

std::string command_line(int argc, char** argv) {
  std::string text = "fesctl";
  for (int i = 1; i < argc; ++i) text += std::string(" ") + argv[i];
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fesctl: model-based control of functional electrical stimulation"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "fesctl " + std::string(fesctl::kVersion));
  auto& registry = fesctl::app::command_registry();
  std::sort(registry.begin(), registry.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  for (auto& registration : registry) registration.install(app);
  if (const std::string unknown = unknown_subcommand(app, argc, argv); !unknown.empty()) {
    std::cerr << "fesctl: error: " << unknown << "\n";
    return 1;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every command-line error (unknown flag, missing or bad
    // value) exits 1 like any other bad input (README "Exit codes"), not CLI11's 100-114.
    return app.exit(e) == 0 ? 0 : 1;
  } catch (const std::bad_alloc&) {
    // Every size and count an option or key sets is bounded; this names the command line
    // should one still reach past the memory there is.
    std::cerr << "fesctl: error: out of memory running '" << command_line(argc, argv)
              << "': a size, count or duration in its options or files is too large\n";
    return 1;
  } catch (const std::length_error& e) {
    std::cerr << "fesctl: error: a size is too large running '" << command_line(argc, argv) << "' ("
              << e.what() << ")\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "fesctl: error: " << e.what() << '\n';
    return 1;
  }
  return fesctl::app::exit_code();
}
