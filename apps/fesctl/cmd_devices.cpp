// fesctl devices check: the safe self-test of a ScienceMode stimulator (no current is ever
// delivered): handshake, mode queries, a zero-current channel list init/update/stop, for
// every part of a --devices spec (the same grammar as the sessions'; --port/--protocol
// is the older spelling of rehastim2:PORT / rehastim1:PORT).
// fesctl devices spec: parses a --devices specification (what a session would open).
// fesctl devices kinds: the registered device kinds and their options.
#include <fmt/format.h>
#include <cmath>

#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "cli_numbers.hpp"
#include "command_registry.hpp"
#include "fesctl/devices/device_check.hpp"
#include "fesctl/devices/device_registry.hpp"
#include "fesctl/devices/device_spec.hpp"
#include "finite_output.hpp"
#include "json_document.hpp"

namespace {

using fesctl::devices::DeviceCheckOptions;
using fesctl::devices::DeviceCheckReport;
using fesctl::devices::GapStatistics;

nlohmann::json gaps_json(const GapStatistics& g) {
  return {{"count", g.count},
          {"min_ms", g.count ? g.min_ms : 0.0},
          {"mean_ms", g.mean_ms()},
          {"max_ms", g.max_ms},
          {"limit_ms",
           std::isfinite(g.limit_ms) ? nlohmann::json(g.limit_ms) : nlohmann::json(nullptr)},  // null: none
          {"over_limit", g.over_limit}};
}

nlohmann::json report_json(const DeviceCheckReport& r) {
  nlohmann::json steps = nlohmann::json::array();
  for (const auto& s : r.steps) {
    steps.push_back({{"step", s.name}, {"ok", s.ok}, {"detail", s.detail}, {"elapsed_ms", s.elapsed_ms}});
  }
  const auto& d = r.decoder;
  return {{"part", r.part},
          {"port", r.port},
          {"protocol", r.protocol},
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

void print_text(const DeviceCheckReport& r) {
  std::cout << fmt::format("devices check {} ({}): {}\n", r.part, r.protocol, r.passed ? "PASSED" : "FAILED");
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

nlohmann::json kinds_json() {
  nlohmann::json kinds = nlohmann::json::array();
  for (const auto& k : fesctl::devices::device_registry().kinds()) {
    nlohmann::json options = nlohmann::json::array();
    for (const auto& o : k->options) {
      options.push_back({{"key", o.key}, {"help", o.help}, {"default", o.default_value}, {"choices", o.choices}});
    }
    kinds.push_back({{"name", k->name},
                     {"summary", k->summary},
                     {"example", k->example},
                     {"takes_port", k->takes_port},
                     {"stimulator", k->brings_stimulator},
                     {"crank", k->brings_crank},
                     {"self_test", static_cast<bool>(k->self_test)},
                     {"options", options}});
  }
  return kinds;
}

fesctl::app::CommandRegistrar reg{"devices", [](CLI::App& root) {
  auto* devices = root.add_subcommand("devices", "ScienceMode stimulators and the MOTOmed");
  devices->require_subcommand(1);

  auto* check = devices->add_subcommand(
      "check", "Safe self-test: handshake, mode query, zero-current channel list init/update/stop");
  auto o = std::make_shared<DeviceCheckOptions>();
  auto spec_text = std::make_shared<std::string>();
  auto protocol = std::make_shared<std::string>("sm2");
  auto json = std::make_shared<bool>(false);
  auto* devices_opt = check->add_option("--devices", *spec_text,
                                        "What to test, as a session's --devices (fesctl devices kinds)");
  auto* port_opt = fesctl::app::add_path(check, "--port", o->port,
                                         "Serial port (e.g. /dev/ttyUSB0 or an emulator link): --devices "
                                         "rehastim2:PORT, or rehastim1:PORT with --protocol sm1");
  port_opt->excludes(devices_opt);
  check->add_option("--protocol", *protocol, "With --port: sm2 (RehaStim2) or sm1 (RehaStim)")
      ->capture_default_str();
  fesctl::app::add_number(check, "--channel", o->channel, "Channel used for the zero-current list (1..8)",
                          {.min = 1, .max = 8})
      ->capture_default_str();
  fesctl::app::add_number(check, "--idle-s", o->idle_s, "Stay idle (watchdog only) after the handshake, s",
                          {.min = 0, .max = 3600})
      ->capture_default_str();
  fesctl::app::add_number(check, "--soak-s", o->soak_s, "Keep the zero-current list running, s",
                          {.min = 0, .max = 3600})
      ->capture_default_str();
  check->add_flag("--json", *json, "Machine-readable report");
  check->callback([o, spec_text, protocol, json] {
    if (spec_text->empty()) {
      if (o->port.empty()) throw std::invalid_argument("devices check: give --devices SPEC (or --port PORT)");
      if (*protocol == "sm2") {
        o->protocol = 2;
      } else if (*protocol == "sm1") {
        o->protocol = 1;
      } else {
        throw std::invalid_argument("--protocol " + *protocol + ": expected sm1 or sm2");
      }
      *spec_text = o->spec_text();
    }
    const fesctl::devices::DeviceSpec spec = fesctl::devices::parse_device_spec(*spec_text);
    const std::vector<DeviceCheckReport> reports = fesctl::devices::run_device_check(spec, o->settings());
    bool passed = !reports.empty();
    for (const DeviceCheckReport& r : reports) passed = passed && r.passed;
    if (*json) {
      // one part: the report itself (the layout of the --port form); more: one per part
      nlohmann::json j;
      if (reports.size() == 1) {
        j = report_json(reports.front());
      } else {
        j = {{"passed", passed}, {"parts", nlohmann::json::array()}};
        for (const DeviceCheckReport& r : reports) j["parts"].push_back(report_json(r));
      }
      j["devices"] = to_string(spec);
      fesctl::app::print_json(fesctl::app::json_document("devices check", j));
    } else {
      for (const DeviceCheckReport& r : reports) print_text(r);
    }
    fesctl::app::set_exit_code(passed ? 0 : 2);
  });

  auto* spec = devices->add_subcommand("spec", "Parse a --devices specification");
  auto text = std::make_shared<std::string>();
  spec->add_option("SPEC", *text,
                   "sim | rehastim2:PORT[,opt=v] | rehastim1:PORT[,opt=v][+motomed:PORT[,opt=v]] | "
                   "motomed:PORT[,opt=v] (all kinds: fesctl devices kinds)")
      ->required();
  spec->callback([text] {
    const fesctl::devices::DeviceSpec s = fesctl::devices::parse_device_spec(*text);
    std::string details;
    for (const auto& part : s.parts) {
      if (!details.empty()) details += "; ";
      details += part.kind->describe ? part.kind->describe(part) : part.kind->summary;
    }
    std::cout << fmt::format("{} ({})\n", to_string(s), details);
  });

  auto* kinds = devices->add_subcommand("kinds", "The device kinds --devices accepts, with their options");
  auto kinds_as_json = std::make_shared<bool>(false);
  kinds->add_flag("--json", *kinds_as_json, "Machine-readable list");
  kinds->callback([kinds_as_json] {
    if (*kinds_as_json) {
      fesctl::app::print_json(fesctl::app::json_document("devices kinds", kinds_json()));
      return;
    }
    for (const auto& k : fesctl::devices::device_registry().kinds()) {
      std::cout << fmt::format("{:<20} {}\n", k->takes_port ? k->name + ":PORT" : k->name, k->summary);
      for (const auto& opt : k->options) {
        std::cout << fmt::format("    ,{}=  {} (default {})\n", opt.key, opt.help, opt.default_value);
      }
      std::cout << fmt::format("    e.g. {}\n", k->example);
    }
  });
}};

}  // namespace
