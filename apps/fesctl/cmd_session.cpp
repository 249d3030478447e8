// fesctl session <name> FILE --out DIR [--replace] [--devices SPEC] [--seed K] [--json]
// [--quiet] [--no-plots]: every registered session (src/sessions/session_registry.cpp) with
// the shared options and exit codes, and `fesctl session list [--json]`. --out holds one
// run: a folder that is not empty is refused unless --replace (sessions/common/output_folder.hpp).
#include <atomic>
#include <csignal>
#include <cstdint>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_numbers.hpp"
#include "command_registry.hpp"
#include "fesctl/design/lqg.hpp"
#include "fesctl/poly/algebra.hpp"
#include "fesctl/sessions/common/output_folder.hpp"
#include "fesctl/sessions/common/session_definition.hpp"
#include "finite_output.hpp"
#include "session_command.hpp"

namespace {

using fesctl::sessions::SessionDefinition;

// Ctrl-C / SIGTERM: stop stimulation at the next loop tick, start no further trial, still
// write summary and report. A signal handler can reach nothing but a global lock-free
// atomic, hence the one global of the program.
std::atomic<bool> g_operator_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free);
extern "C" void on_stop_signal(int) { g_operator_stop.store(true); }

struct SharedArgs {
  std::string config_path;
  std::string out_dir;
  std::string devices = "sim";
  std::optional<std::uint64_t> seed;
  bool json = false;
  bool quiet = false;
  bool no_plots = false;
  bool replace = false;
};

// A controller design that cannot be made on the identified or given plant (an LQG
// condition (C1)-(C3) or (2.48), a common factor of A and B) is a refusal (exit 2 with the
// reason), in every session, as failed margins are; not bad input (exit 1).
fesctl::sessions::SessionOutcome run_refusing_impossible_designs(
    const SessionDefinition& session, const fesctl::sessions::SessionRequest& request) {
  auto refused = [](const std::exception& e) {
    fesctl::sessions::SessionOutcome out;
    out.exit = fesctl::sessions::SessionExit::design_refused;
    out.message = std::string("error: the controller design was refused: ") + e.what();
    return out;
  };
  try {
    return session.run(request);
  } catch (const fesctl::design::LqgConditionError& e) {
    return refused(e);
  } catch (const fesctl::poly::NotCoprimeError& e) {
    return refused(e);
  }
}

void run_session(const SessionDefinition& session, const SharedArgs& a) {
  fesctl::sessions::SessionRequest request;
  request.config_path = a.config_path;
  request.out_dir = a.out_dir;
  request.devices = a.devices;
  if (a.seed) request.seed = *a.seed;
  request.progress = (a.quiet || a.json) ? nullptr : &std::cout;
  request.plots = !a.no_plots;
  request.stop_flag = &g_operator_stop;
  request.command = "session " + session.name;
  fesctl::sessions::prepare_output_folder(a.out_dir, a.replace);
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  const fesctl::sessions::SessionOutcome out = run_refusing_impossible_designs(session, request);
  // summary.json holds only finite numbers (an infinity would read as null, like a missing
  // value), or the command fails naming the key; --json prints it through the same check.
  const std::string non_finite = fesctl::app::first_non_finite(out.document);
  if (!non_finite.empty()) {
    throw std::runtime_error("session " + session.name + ": " + non_finite + " in " + out.summary_path +
                             " is not finite (the result diverged or overflowed); the run is no result");
  }
  if (a.json) {
    if (!out.document.is_null()) fesctl::app::print_json(out.document);
  } else if (a.quiet) {
    std::cout << (out.report_path.empty() ? out.summary_path : out.report_path) << '\n';
  }
  if (!out.message.empty()) std::cerr << "fesctl: " << out.message << '\n';
  fesctl::app::set_exit_code(static_cast<int>(out.exit));
}

void add_session(CLI::App& parent, const SessionDefinition& session) {
  auto args = std::make_shared<SharedArgs>();
  CLI::App* cmd = parent.add_subcommand(session.name, session.description);
  cmd->add_option("config", args->config_path, "Session file (TOML), e.g. examples/*.toml")
      ->required()
      ->check(CLI::ExistingFile);
  fesctl::app::add_path(cmd, "--out", args->out_dir,
                        "Output directory (created; holds one run: refused when not empty, see --replace)")
      ->required();
  cmd->add_flag(
      "--replace", args->replace,
      "Remove the previous run in --out (a folder with its session.log or summary.json) before this one");
  cmd->add_option("--devices", args->devices,
                  "Devices: sim (the virtual subject of the file) or e.g. rehastim2:/dev/ttyUSB0, "
                  "rehastim1:/dev/ttyUSB0+motomed:/dev/ttyUSB1")
      ->capture_default_str();
  fesctl::app::add_number(cmd, "--seed", args->seed,
                          "Overrides the file's seed (simulated noise, test signals)",
                          {.min = 0, .max = 1.8e19});
  cmd->add_flag("--json", args->json, "Print summary.json on stdout instead of progress");
  cmd->add_flag("--quiet", args->quiet, "No progress; print only the report (or summary) path");
  cmd->add_flag("--no-plots", args->no_plots, "Skip the gnuplot figures");
  if (session.add_options) session.add_options(*cmd);
  cmd->callback([&session, args] { run_session(session, *args); });
}

void add_list(CLI::App& parent) {
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd = parent.add_subcommand("list", "The sessions fesctl can run");
  cmd->add_flag("--json", *json, R"(Print {"sessions": [{"name", "description"}, ...]})");
  cmd->callback([json] {
    nlohmann::json list = nlohmann::json::array();
    for (const SessionDefinition& s : fesctl::sessions::session_registry()) {
      if (*json) {
        list.push_back({{"name", s.name}, {"description", s.description}});
      } else {
        std::cout << s.name << "  " << s.description << '\n';
      }
    }
    if (*json) std::cout << nlohmann::json{{"sessions", list}}.dump(2) << '\n';
  });
}

}  // namespace

static fesctl::app::CommandRegistrar sessions_registrar{"session", [](CLI::App& root) {
  CLI::App& parent = fesctl::app::session_command(root);
  add_list(parent);
  for (const SessionDefinition& s : fesctl::sessions::session_registry()) add_session(parent, s);
}};
