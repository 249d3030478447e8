#pragma once
// The latency sweep (thesis §4.4.3): at constant pulse width, currents and frequency, one
// cycling trial per value of the latency T_L of (4.4) (every channel's); the steady mean
// cadence and its ripple of each (latency_choice.hpp), and the T_L that gives high, smooth
// cadence. With --devices sim every trial runs on a fresh virtual subject of the same
// seed (a rested rider: fatigue does not favour the first values); on hardware the
// trials run one after the other with rest_s between them.
//
// Writes <out>/summary.json (LatencySweepResult::to_json), <out>/session.log,
// <out>/logs/latency_<T>ms.csv|.mat (every trial, journalled while it runs),
// <out>/plots/latency_sweep.svg (mean cadence and ripple over T_L) and <out>/report.html.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fesctl/sessions/common/session_definition.hpp"
#include "fesctl/sessions/common/session_document.hpp"
#include "fesctl/sessions/latency_sweep/latency_choice.hpp"
#include "fesctl/sessions/latency_sweep/latency_sweep_config.hpp"

namespace fesctl::sessions {

struct LatencySweepResult {
  SessionHeader header{"latency-sweep", "session latency-sweep"};
  std::string subject, devices;
  std::uint64_t seed = 0;
  double pulse_width_us = 0.0;
  std::vector<LatencyPoint> points;
  std::optional<std::size_t> chosen;  ///< index into points; nullopt: no trial completed
  /// The subject's own pattern latency (sim), for comparison with the chosen value.
  std::optional<double> subject_latency_ms;
  bool completed = false;  ///< every planned trial ran (no operator stop)
  std::vector<std::string> journals, figures;
  nlohmann::json config;
  nlohmann::json to_json() const;
};

SessionDefinition latency_sweep_session();

}  // namespace fesctl::sessions
