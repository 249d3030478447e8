// fesctl session <name> FILE --out DIR [--replace] [--devices SPEC] [--seed K] [--json]
// [--quiet] [--no-plots] [--realtime] [--live HOST:PORT [--live-allow-remote]]: every registered session
// (src/sessions/session_registry.cpp) with the shared options and exit codes, and `fesctl session list
// [--json]`. --out holds one run: a folder that is not empty is refused unless --replace
// (sessions/common/output_folder.hpp).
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
#include "fesctl/runtime/live_feed.hpp"
#include "fesctl/runtime/operator_stop.hpp"
#include "fesctl/runtime/wall_pacer.hpp"
#include "fesctl/sessions/common/output_folder.hpp"
#include "fesctl/sessions/common/session_definition.hpp"
#include "finite_output.hpp"
#include "live_server.hpp"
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
  bool realtime = false;           ///< pace a simulated session at wall-clock speed
  std::string live;                ///< HOST:PORT of the live view ("" : none)
  bool live_allow_remote = false;  ///< serve non-loopback addresses, with a token
};

// --live: the feed every recorder publishes to while the session runs, and its web server.
struct LiveView {
  fesctl::runtime::LiveFeed feed;
  std::unique_ptr<fesctl::app::LiveServer> server;
  LiveView(const SharedArgs& a, const std::string& session_name) {
    server = std::make_unique<fesctl::app::LiveServer>(feed, fesctl::app::parse_live_endpoint(a.live),
                                                       a.live_allow_remote, g_operator_stop, session_name);
    fesctl::runtime::install_live_feed(&feed);
  }
  ~LiveView() { fesctl::runtime::install_live_feed(nullptr); }
  LiveView(const LiveView&) = delete;
  LiveView& operator=(const LiveView&) = delete;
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
  std::unique_ptr<LiveView> live;
  if (!a.live.empty()) live = std::make_unique<LiveView>(a, session.name);  // refuses a bad address first
  fesctl::sessions::prepare_output_folder(a.out_dir, a.replace);
  fesctl::runtime::set_wall_pacing(a.realtime);
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  if (live) std::cerr << "fesctl: live view at " << live->server->url() << std::endl;
  // Loops built without the request in reach (the ergometer rig) read the flag from here.
  fesctl::runtime::install_operator_stop(&g_operator_stop);
  fesctl::sessions::SessionOutcome out;
  try {
    out = run_refusing_impossible_designs(session, request);
  } catch (const std::exception& e) {
    fesctl::runtime::install_operator_stop(nullptr);
    if (!g_operator_stop.load()) throw;
    // a test cut short by the stop may leave its procedure nothing to work on: still a stop
    out.exit = fesctl::sessions::SessionExit::operator_stop;
    out.message = std::string("stopped by the operator: ") + e.what();
  }
  fesctl::runtime::install_operator_stop(nullptr);
  using fesctl::sessions::SessionExit;
  if (g_operator_stop.load() && (out.exit == SessionExit::ok || out.exit == SessionExit::trial_stopped)) {
    // the session's own record says which test the stop cut short; the exit says who stopped it
    out.exit = SessionExit::operator_stop;
    out.message =
        "stopped by the operator (summary written)" + (out.message.empty() ? "" : ": " + out.message);
  }
  // Every number a session writes is finite (summary.json writes NaN and inf as null, which
  // reads like "not applicable"): the record is kept, the command says which one and fails.
  if (const std::string key = fesctl::app::first_non_finite(out.document); !key.empty()) {
    out.message = fmt::format("{}: {} is not finite (written as null; the result diverged or overflowed){}",
                              out.summary_path.empty() ? "summary" : out.summary_path, key,
                              out.message.empty() ? "" : "; " + out.message);
    if (out.exit == SessionExit::ok) out.exit = SessionExit::bad_input;
  }
  if (live) {
    live->server->finish({{"exit_code", static_cast<int>(out.exit)},
                          {"message", out.message},
                          {"summary", out.summary_path},
                          {"stop_reason", out.exit == fesctl::sessions::SessionExit::operator_stop
                                              ? nlohmann::json("operator_stop")
                                              : nlohmann::json(nullptr)}});
  }
  if (a.json) {
    // the text of summary.json as the session wrote it (a non-finite number was named above)
    if (!out.document.is_null()) std::cout << out.document.dump(2) << '\n';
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
  cmd->add_flag(
      "--realtime", args->realtime,
      "Pace a simulated session at wall-clock speed (hardware and the emulator are real time already)");
  cmd->add_option("--live", args->live,
                  "Serve a live view of the session at HOST:PORT (e.g. 127.0.0.1:8765): plots, state, a stop "
                  "button; loopback addresses only unless --live-allow-remote");
  cmd->add_flag(
      "--live-allow-remote", args->live_allow_remote,
      "Let --live listen on a non-loopback address; every request then needs the token printed at start");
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
