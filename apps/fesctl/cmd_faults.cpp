// fesctl faults [--json] [--devices SPEC]: the fault drill (sessions/faults/fault_drill.hpp).
// Every fault the runtime guards against is made on the isotonic cycling rig; the table
// says whether stimulation stopped within one stimulation period and whether any pulse the
// stimulator received was beyond the configured limits. Exit code 1 when a fault fails.
#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <system_error>

#include <unistd.h>

#include "command_registry.hpp"
#include "fesctl/sessions/faults/fault_drill.hpp"
#include "fesctl/sessions/isotonic/isotonic_config.hpp"
#include "json_document.hpp"

namespace {

using namespace fesctl;

struct FaultsArgs {
  bool json = false;
  std::string devices = "sim";
  std::string config_path;
};

void print_table(const sessions::FaultDrillResult& r) {
  std::cout << fmt::format("faults on {} (stimulation period {} ms, limits {} us, {} mA)\n", r.devices,
                           r.stim_period_ms, r.max_pulse_width_us, r.max_current_mA);
  std::cout << fmt::format("  {:<24} {:<8} {:<22} {:>12} {:>16} {:>10}  {}\n", "fault", "stopped",
                           "stop reason", "allowance ms", "to zero stim ms", "beyond", "");
  for (const sessions::FaultOutcome& f : r.faults) {
    std::cout << fmt::format("  {:<24} {:<8} {:<22} {:>12.0f} {:>16.1f} {:>10}  {}\n",
                             sessions::to_string(f.fault), f.stopped ? "yes" : "no",
                             runtime::to_string(f.stop_reason), f.allowance_ms, f.time_to_zero_stimulation_ms,
                             f.pulses_beyond_limits, f.passed() ? "ok" : "FAILED");
  }
}

void run_faults(const FaultsArgs& a) {
  sessions::FaultDrillOptions o;
  if (a.config_path.empty()) {
    o.config.subject = "S1";
    // hardware needs the channels; S1's own pattern (thesis Table 6.1), as the emulator's rider S1
    if (a.devices != "sim") o.config.stimulation.channels = sessions::table_6_1_channels();
  } else {
    o.config = sessions::load_isotonic_config(a.config_path);
  }
  o.devices = a.devices;
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / fmt::format("fesctl-faults-{}", static_cast<long>(::getpid()));
  std::filesystem::create_directories(dir);
  o.log_dir = dir.string();
  sessions::FaultDrillResult r;
  try {
    r = sessions::run_fault_drill(o);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
    throw;
  }
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  if (a.json) {
    std::cout << app::json_document("faults", r.to_json()).dump(2) << "\n";
  } else {
    print_table(r);
  }
  if (!r.all_passed()) {
    std::cerr << "error: a fault did not stop stimulation within one stimulation period or a pulse left the "
                 "limits\n";
    app::set_exit_code(1);
  }
}

fesctl::app::CommandRegistrar reg{
    "faults", [](CLI::App& root) {
      auto args = std::make_shared<FaultsArgs>();
      auto* cmd = root.add_subcommand("faults",
                                      "Make every fault the runtime guards against on the cycling rig; time "
                                      "to zero stimulation per fault");
      cmd->add_flag("--json", args->json, "print JSON");
      cmd->add_option("--devices", args->devices,
                      "devices to run on (as a session's --devices; default sim: the virtual subject S1)")
          ->capture_default_str();
      cmd->add_option("--config", args->config_path,
                      "isotonic session file for the rig, pattern and safety limits (default: the defaults, "
                      "subject S1)")
          ->check(CLI::ExistingFile);
      cmd->callback([args] { run_faults(*args); });
    }};

}  // namespace
