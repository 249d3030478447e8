// fesctl emulate rehastim2|rehastim1 --link PATH: a byte-exact emulated stimulator (and
// MOTOmed) on a pseudo-terminal linked at PATH, until SIGINT/SIGTERM or --duration-s.
// Prints what the device saw (handshakes, watchdog expiries, gaps between packets).
// rehastim1 --motomed-link PATH2 adds a RehaStim2 + MOTOmed on a second pty whose crank is
// the one the RehaStim's pulses drive (one SharedCrankModel, one clock for both devices):
// the rig of `--devices rehastim1:PATH+motomed:PATH2`.
#include <fmt/format.h>
#include <signal.h>

#include <chrono>
#include <ctime>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "cli_numbers.hpp"
#include "command_registry.hpp"
#include "fesctl/emulator/emulated_device_kinds.hpp"
#include "fesctl/emulator/emulator_runner.hpp"
#include "fesctl/emulator/shared_crank_model.hpp"
#include "finite_output.hpp"
#include "json_document.hpp"

namespace {

using namespace fesctl::emulator;

struct EmulateArgs {
  std::string link;
  std::string motomed_link;
  bool motomed = false;
  std::string rider = "simple";
  double initial_cadence_rpm = 0.0;
  double gear_resistance_Nms = 0.05;
  std::uint64_t seed = 1;
  double duration_s = 0.0;
  bool json = false;
};

// Blocks SIGINT/SIGTERM (before the emulator threads start, so they inherit the mask)
// and waits for one synchronously: no signal handler, no global flag.
class SignalWait {
 public:
  SignalWait() {
    sigemptyset(&set_);
    sigaddset(&set_, SIGINT);
    sigaddset(&set_, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set_, &old_);
  }
  ~SignalWait() { pthread_sigmask(SIG_SETMASK, &old_, nullptr); }
  /// True when a signal arrived within `seconds`.
  bool wait(double seconds) {
    timespec ts{static_cast<time_t>(seconds), static_cast<long>((seconds - static_cast<double>(static_cast<time_t>(seconds))) * 1e9)};
    return sigtimedwait(&set_, nullptr, &ts) > 0;
  }

 private:
  sigset_t set_{};
  sigset_t old_{};
};

template <class Runner>
void run_until_done(Runner& emu, const EmulateArgs& a, SignalWait& signals) {
  std::cerr << fmt::format("fesctl emulate: device on {} (linked at {}); Ctrl-C to stop\n",
                           emu.port(), a.link);
  const auto t0 = std::chrono::steady_clock::now();
  for (;;) {
    if (signals.wait(0.2)) break;
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (a.duration_s > 0.0 && t >= a.duration_s) break;
  }
}

nlohmann::json gaps(const fesctl::devices::GapStatistics& g) {
  return {{"count", g.count},
          {"min_ms", g.count ? g.min_ms : 0.0},
          {"mean_ms", g.mean_ms()},
          {"max_ms", g.max_ms},
          {"over_1200_ms", g.over_limit}};
}

nlohmann::json rehastim2_stats(Rehastim2Emulator& emu, const EmulateArgs& a) {
  return emu.with_device([&](Rehastim2Device& d, double t) {
    const auto& s = d.stats();
    const auto& c = d.decoder_counters();
    return nlohmann::json{{"device", "rehastim2"},
                          {"motomed", a.motomed},
                          {"realtime", emu.realtime()},
                          {"rider", a.rider},
                          {"uptime_s", t},
                          {"handshakes", s.handshakes},
                          {"inits_sent", s.inits_sent},
                          {"watchdog_expiries", s.watchdog_expiries},
                          {"frames_received", s.frames_received},
                          {"receive_errors", c.errors()},
                          {"acks_sent", s.acks_sent},
                          {"errors_answered", s.errors_answered},
                          {"unknown_commands", s.unknown_commands},
                          {"list_passes", s.list_passes},
                          {"single_pulses", s.single_pulses},
                          {"actual_values_sent", s.actual_values_sent},
                          {"rx_gaps", gaps(s.rx_gaps)},
                          {"last_stop_reason", s.last_stop_reason}};
  });
}

void run_rehastim2(const EmulateArgs& a) {
  SignalWait signals;
  Rehastim2DeviceOptions o;
  o.motomed = a.motomed;
  o.rider = a.rider;
  o.initial_cadence_rpm = a.initial_cadence_rpm;
  o.gear_resistance_Nms = a.gear_resistance_Nms;
  o.seed = a.seed;
  Rehastim2Emulator emu(a.link, Rehastim2Device{o});
  run_until_done(emu, a, signals);
  const nlohmann::json j = rehastim2_stats(emu, a);
  if (a.json) {
    fesctl::app::print_json(fesctl::app::json_document("emulate rehastim2", j));
  } else {
    std::cout << fmt::format(
        "rehastim2 emulator: {} handshakes, {} watchdog expiries, {} frames ({} receive errors), "
        "{} list passes; gaps between packets max {:.2f} ms (mean {:.2f}, n {})\n",
        j["handshakes"].get<std::uint64_t>(), j["watchdog_expiries"].get<std::uint64_t>(),
        j["frames_received"].get<std::uint64_t>(), j["receive_errors"].get<std::uint64_t>(),
        j["list_passes"].get<std::uint64_t>(), j["rx_gaps"]["max_ms"].get<double>(),
        j["rx_gaps"]["mean_ms"].get<double>(), j["rx_gaps"]["count"].get<std::uint64_t>());
  }
}

nlohmann::json rehastim1_stats(Rehastim1Emulator& emu) {
  return emu.with_device([&](Rehastim1Device& d, double t) {
    const auto& s = d.stats();
    return nlohmann::json{{"device", "rehastim1"},
                          {"uptime_s", t},
                          {"commands", s.commands},
                          {"receive_errors", d.decoder_counters().errors()},
                          {"acks", s.acks},
                          {"nacks", s.nacks},
                          {"list_passes", s.list_passes},
                          {"single_pulses", s.single_pulses},
                          {"delivered_charge_uC", d.crank().total_charge_uC()}};
  });
}

void run_rehastim1(const EmulateArgs& a) {
  SignalWait signals;
  std::unique_ptr<CrankModel> model =
      make_crank_model(a.rider, {}, a.gear_resistance_Nms, a.initial_cadence_rpm, a.seed);
  if (a.motomed_link.empty()) {
    Rehastim1Emulator emu(a.link, Rehastim1Device{std::shared_ptr<CrankModel>(std::move(model))});
    run_until_done(emu, a, signals);
    const nlohmann::json j = fesctl::app::json_document("emulate rehastim1", rehastim1_stats(emu));
    fesctl::app::print_json(j, a.json ? 2 : -1);
    return;
  }
  // One crank for both devices, one clock for both runners (advance_to ignores times not
  // after the model's).
  const auto crank = std::make_shared<SharedCrankModel>(std::move(model));
  Rehastim2DeviceOptions o;
  o.motomed = true;
  o.crank_model = crank;
  const auto epoch = std::chrono::steady_clock::now();
  Rehastim1Emulator emu(a.link, Rehastim1Device{crank}, epoch);
  Rehastim2Emulator motomed(a.motomed_link, Rehastim2Device{o}, epoch);
  std::cerr << fmt::format("fesctl emulate: RehaStim2 + MOTOmed (crank of the RehaStim's rider) on {} (linked at {})\n",
                           motomed.port(), a.motomed_link);
  run_until_done(emu, a, signals);
  nlohmann::json j = rehastim1_stats(emu);
  EmulateArgs a2 = a;
  a2.motomed = true;
  j["motomed_link"] = rehastim2_stats(motomed, a2);
  if (a.json) {
    fesctl::app::print_json(fesctl::app::json_document("emulate rehastim1", j));
  } else {
    const nlohmann::json& m = j["motomed_link"];
    std::cout << fmt::format(
        "rehastim1 emulator: {} commands ({} NACKs, {} receive errors), {} list passes, {:.0f} uC delivered; "
        "MOTOmed link: {} handshakes, {} watchdog expiries, {} ActualValues, {} refused commands\n",
        j["commands"].get<std::uint64_t>(), j["nacks"].get<std::uint64_t>(), j["receive_errors"].get<std::uint64_t>(),
        j["list_passes"].get<std::uint64_t>(), j["delivered_charge_uC"].get<double>(),
        m["handshakes"].get<std::uint64_t>(), m["watchdog_expiries"].get<std::uint64_t>(),
        m["actual_values_sent"].get<std::uint64_t>(), m["errors_answered"].get<std::uint64_t>());
  }
}

void add_rider_options(CLI::App* cmd, const std::shared_ptr<EmulateArgs>& a) {
  fesctl::app::add_number(cmd, "--initial-cadence-rpm", a->initial_cadence_rpm,
                          "Cyclist riders: crank speed at power-on (as if brought up to speed)",
                          {.min = 0, .max = 300})
      ->capture_default_str();
  fesctl::app::add_number(cmd, "--gear-resistance-Nms", a->gear_resistance_Nms,
                          "Cyclist riders: trainer resistance per MOTOmed gear, N m s", {.min = 0, .max = 10})
      ->capture_default_str();
  fesctl::app::add_number(
      cmd, "--seed", a->seed,
      "Cyclist riders: torque-noise seed (use the session file's seed to compare with --devices sim)",
      {.min = 0, .max = 1.8e19})
      ->capture_default_str();
}

void add_common(CLI::App* cmd, const std::shared_ptr<EmulateArgs>& a) {
  fesctl::app::add_path(cmd, "--link", a->link, "Path of the symlink to the emulated serial port")
      ->required();
  fesctl::app::add_number(cmd, "--duration-s", a->duration_s,
                          "Stop after this many seconds (0 = until Ctrl-C)", {.min = 0, .max = 86400})
      ->capture_default_str();
  cmd->add_flag("--json", a->json, "Print the device's statistics as JSON on exit");
  cmd->add_option("--rider", a->rider,
                  "Crank driven by the delivered stimulation: simple, or a virtual cyclist "
                  "preset (S1, S2)")
      ->capture_default_str();
}

// The emulated kinds of --devices (emulated-rehastim2, emulated-rehastim1) for every
// command of the program; this file is compiled into the program, so the object is kept.
[[maybe_unused]] const bool emulated_device_kinds_added = [] {
  fesctl::emulator::add_emulated_device_kinds(fesctl::devices::device_registry());
  return true;
}();

fesctl::app::CommandRegistrar reg{"emulate", [](CLI::App& root) {
  auto* emulate = root.add_subcommand("emulate", "Byte-exact emulated devices on a pseudo-terminal");
  emulate->require_subcommand(1);
  auto a2 = std::make_shared<EmulateArgs>();
  auto* rs2 = emulate->add_subcommand("rehastim2", "RehaStim2 (ScienceMode2), optionally with a MOTOmed");
  add_common(rs2, a2);
  rs2->add_flag("--motomed", a2->motomed, "A MOTOmed is connected (ActualValues at 50 Hz)");
  add_rider_options(rs2, a2);
  rs2->callback([a2] {
    if (a2->duration_s < 0) throw std::invalid_argument(fmt::format("--duration-s = {} < 0", a2->duration_s));
    run_rehastim2(*a2);
  });
  auto a1 = std::make_shared<EmulateArgs>();
  auto* rs1 = emulate->add_subcommand("rehastim1", "RehaStim (ScienceMode1), optionally with a RehaStim2 + MOTOmed as its crank");
  add_common(rs1, a1);
  fesctl::app::add_path(rs1, "--motomed-link", a1->motomed_link,
                        "Also emulate a RehaStim2 + MOTOmed at this path whose crank is driven by this "
                        "RehaStim's pulses (for --devices rehastim1:LINK+motomed:MOTOMED_LINK)");
  add_rider_options(rs1, a1);
  rs1->callback([a1] {
    if (a1->duration_s < 0) throw std::invalid_argument(fmt::format("--duration-s = {} < 0", a1->duration_s));
    if (!a1->motomed_link.empty() && a1->motomed_link == a1->link) {
      throw std::invalid_argument(fmt::format("--motomed-link {}: the same path as --link", a1->motomed_link));
    }
    run_rehastim1(*a1);
  });
}};

}  // namespace
