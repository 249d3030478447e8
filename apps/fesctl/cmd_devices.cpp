// fesctl devices check: the safe self-test of a ScienceMode stimulator (no current is ever
// delivered): handshake, mode queries, a zero-current channel list init/update/stop.
// fesctl devices spec: parses a --devices specification (what a session would open).
#include <fmt/format.h>

#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "command_registry.hpp"
#include "fesctl/devices/device_check.hpp"
#include "fesctl/devices/device_spec.hpp"

namespace {

using fesctl::devices::DeviceCheckOptions;
using fesctl::devices::DeviceCheckReport;
using fesctl::devices::GapStatistics;

nlohmann::json gaps_json(const GapStatistics& g) {
  return {{"count", g.count},
          {"min_ms", g.count ? g.min_ms : 0.0},
          {"mean_ms", g.mean_ms()},
          {"max_ms", g.max_ms},
          {"limit_ms", g.limit_ms},
          {"over_limit", g.over_limit}};
}

nlohmann::json report_json(const DeviceCheckOptions& o, const DeviceCheckReport& r) {
  nlohmann::json steps = nlohmann::json::array();
  for (const auto& s : r.steps) {
    steps.push_back({{"step", s.name}, {"ok", s.ok}, {"detail", s.detail}, {"elapsed_ms", s.elapsed_ms}});
  }
  const auto& d = r.decoder;
  return {{"port", o.port},
          {"protocol", fmt::format("sm{}", o.protocol)},
          {"passed", r.passed},
          {"steps", steps},
          {"protocol_version", r.protocol_version},
          {"low_latency", r.low_latency},
          {"realtime", r.realtime},
          {"packets_sent", r.packets_sent},
          {"updates_sent", r.updates_sent},
          {"watchdogs_sent", r.watchdogs_sent},
          {"ack_timeouts", r.ack_timeouts},
          {"resends", r.resends},
          {"nacks", r.nacks},
          {"tx_gaps", gaps_json(r.tx_gaps)},
          {"decoder",
           {{"frames", d.frames},
            {"garbage_bytes", d.garbage_bytes},
            {"crc_errors", d.crc_errors},
            {"length_errors", d.length_errors},
            {"header_errors", d.header_errors},
            {"aborted_frames", d.aborted_frames},
            {"overlong_frames", d.overlong_frames},
            {"bad_escapes", d.bad_escapes},
            {"short_frames", d.short_frames}}},
          {"fault", r.fault}};
}

void print_text(const DeviceCheckOptions& o, const DeviceCheckReport& r) {
  std::cout << fmt::format("devices check {} (sm{}): {}\n", o.port, o.protocol,
                           r.passed ? "PASSED" : "FAILED");
  for (const auto& s : r.steps) {
    std::cout << fmt::format("  [{}] {:<44} {:8.1f} ms  {}\n", s.ok ? " ok " : "FAIL", s.name,
                             s.elapsed_ms, s.detail);
  }
  std::cout << fmt::format(
      "  packets sent {} (updates {}, watchdogs {}), ack timeouts {}, resends {}, "
      "receive errors {}, low-latency {}, realtime thread {}\n",
      r.packets_sent, r.updates_sent, r.watchdogs_sent, r.ack_timeouts, r.resends,
      r.decoder.errors(), r.low_latency ? "on" : "unavailable", r.realtime ? "yes" : "no");
  if (r.tx_gaps.count) {
    std::cout << fmt::format("  gaps between sent packets: n {} min {:.2f} mean {:.2f} max {:.2f} ms\n",
                             r.tx_gaps.count, r.tx_gaps.min_ms, r.tx_gaps.mean_ms(),
                             r.tx_gaps.max_ms);
  }
  if (!r.fault.empty()) std::cout << "  fault: " << r.fault << "\n";
}

fesctl::app::CommandRegistrar reg{"devices", [](CLI::App& root) {
  auto* devices = root.add_subcommand("devices", "ScienceMode stimulators and the MOTOmed");
  devices->require_subcommand(1);

  auto* check = devices->add_subcommand(
      "check", "Safe self-test: handshake, mode query, zero-current channel list init/update/stop");
  auto o = std::make_shared<DeviceCheckOptions>();
  auto protocol = std::make_shared<std::string>("sm2");
  auto json = std::make_shared<bool>(false);
  check->add_option("--port", o->port, "Serial port (e.g. /dev/ttyUSB0 or an emulator link)")
      ->required();
  check->add_option("--protocol", *protocol, "sm2 (RehaStim2) or sm1 (RehaStim)")
      ->capture_default_str();
  check->add_option("--channel", o->channel, "Channel used for the zero-current list (1..8)")
      ->capture_default_str();
  check->add_option("--idle-s", o->idle_s, "Stay idle (watchdog only) after the handshake, s")
      ->capture_default_str();
  check->add_option("--soak-s", o->soak_s, "Keep the zero-current list running, s")
      ->capture_default_str();
  check->add_flag("--json", *json, "Machine-readable report");
  check->callback([o, protocol, json] {
    if (*protocol == "sm2") {
      o->protocol = 2;
    } else if (*protocol == "sm1") {
      o->protocol = 1;
    } else {
      throw std::invalid_argument("--protocol " + *protocol + ": expected sm1 or sm2");
    }
    const DeviceCheckReport r = fesctl::devices::run_device_check(*o);
    if (*json) {
      std::cout << report_json(*o, r).dump(2) << "\n";
    } else {
      print_text(*o, r);
    }
    fesctl::app::set_exit_code(r.passed ? 0 : 2);
  });

  auto* spec = devices->add_subcommand("spec", "Parse a --devices specification");
  auto text = std::make_shared<std::string>();
  spec->add_option("SPEC", *text,
                   "sim | rehastim2:PORT[,opt=v] | rehastim1:PORT[,opt=v][+motomed:PORT[,opt=v]] | "
                   "motomed:PORT[,opt=v]")
      ->required();
  spec->callback([text] {
    using fesctl::devices::DeviceKind;
    const fesctl::devices::DeviceSpec s = fesctl::devices::parse_device_spec(*text);
    const auto sm2 = [](const fesctl::devices::Rehastim2Options& link) {
      return fmt::format("watchdog {} ms, ack timeout {} ms", link.watchdog_period_ms, link.ack_timeout_ms);
    };
    std::string details;
    if (s.kind == DeviceKind::rehastim1) {
      details = fmt::format("RehaStim ack timeout {} ms", s.rehastim1.ack_timeout_ms);
      if (s.motomed) {
        details += fmt::format("; MOTOmed link {}, trainer {}", sm2(s.motomed->rehastim2),
                               s.motomed->rehastim2.motomed_trainer == 1 ? "arms" : "legs");
      }
    } else {
      details = sm2(s.rehastim2);
    }
    std::cout << fmt::format("{} ({})\n", to_string(s), details);
  });
}};

}  // namespace
