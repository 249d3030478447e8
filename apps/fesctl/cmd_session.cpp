// fesctl session isotonic-cadence: the isotonic cadence-control session (seed 000 §3-4,
// thesis §6.3) on simulated or real devices.
#include <atomic>
#include <csignal>
#include <iostream>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "command_registry.hpp"
#include "session_command.hpp"
#include "fesctl/sessions/isotonic_config.hpp"
#include "fesctl/sessions/isotonic_session.hpp"

namespace {

// Ctrl-C / SIGTERM: stop stimulation at the next loop tick, start no further test, still
// write summary and report. A signal handler can reach nothing but a global lock-free
// atomic, hence the one global of the program.
std::atomic<bool> g_operator_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free);
extern "C" void on_stop_signal(int) { g_operator_stop.store(true); }

struct IsotonicArgs {
  std::string config_path;
  std::string out_dir;
  std::string devices = "sim";
  long long seed = -1;
  bool json = false;
  bool quiet = false;
  bool no_plots = false;
};

void run_isotonic(const IsotonicArgs& a) {
  fesctl::sessions::IsotonicConfig config = fesctl::sessions::load_isotonic_config(a.config_path);
  fesctl::sessions::IsotonicSessionOptions o;
  o.out_dir = a.out_dir;
  o.devices = a.devices;
  if (a.seed >= 0) o.seed = static_cast<std::uint64_t>(a.seed);
  o.progress = (a.quiet || a.json) ? nullptr : &std::cout;
  o.plots = !a.no_plots;
  o.stop_flag = &g_operator_stop;
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  const fesctl::sessions::IsotonicSessionResult r = fesctl::sessions::run_isotonic_session(config, o);
  if (a.json) {
    std::cout << r.summary.dump(2) << '\n';
  } else if (a.quiet) {
    std::cout << r.report_path << '\n';
  }
  if (g_operator_stop.load()) {
    std::cerr << "fesctl: stopped by the operator (stimulation stopped; summary and report written)\n";
    fesctl::app::set_exit_code(130);
  } else if (!r.prbs_completed) {
    std::cerr << "fesctl: error: Test PRBS was stopped (" << r.prbs_stop_reason << "), nothing to identify; see "
              << r.summary_path << '\n';
    fesctl::app::set_exit_code(3);
  } else if (!r.design_accepted) {
    std::cerr << "fesctl: error: the controller design failed its margins: " << r.design_refusal << '\n';
    fesctl::app::set_exit_code(2);
  } else if (!r.all_tests_completed) {
    std::cerr << "fesctl: warning: a test was stopped by the safety supervisor (see summary.json stop_reasons)\n";
    fesctl::app::set_exit_code(3);
  }
}

}  // namespace

static fesctl::app::CommandRegistrar isotonic_registrar{"session-isotonic-cadence", [](CLI::App& root) {
  CLI::App& session = fesctl::app::session_command(root);
  auto args = std::make_shared<IsotonicArgs>();
  CLI::App* cmd = session.add_subcommand(
      "isotonic-cadence",
      "Cadence control on an isotonic trainer: Test PRBS, identification, LQG design with S_d, Tests CT and DR "
      "(and the same without S_d); writes summary.json, logs and report.html");
  cmd->add_option("config", args->config_path, "Session file (TOML), e.g. examples/isotonic_cadence.toml")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", args->out_dir, "Output directory (created)")->required();
  cmd->add_option("--devices", args->devices,
                  "Devices: sim (virtual subject of the file) or e.g. rehastim2:/dev/ttyUSB0, "
                  "rehastim1:/dev/ttyUSB0+motomed:/dev/ttyUSB1")
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "Overrides the file's seed (simulated noise and PRBS phase)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--json", args->json, "Print summary.json on stdout instead of progress");
  cmd->add_flag("--quiet", args->quiet, "No progress; print only the report path");
  cmd->add_flag("--no-plots", args->no_plots, "Skip the gnuplot figures");
  cmd->callback([args] { run_isotonic(*args); });
}};
