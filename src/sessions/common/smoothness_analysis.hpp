#pragma once
// Motion smoothness of a recorded cycling journal (thesis §4.6.2): the cadence against the
// crank angle, mean ± std over the rotations (Fig. 4.17); the cadence spectrum after
// removing mean and drift, with its peaks at once and twice the cadence frequency
// (Fig. 4.18: the left/right asymmetry and the legs' weight); and per cycle the "virtual"
// static start and stop angles of one channel against its specified interval (Fig. 4.19).
//
// The journal is a session's logs/<test>.csv: columns t_s, angle_rad, cadence_rpm and
// pw_ch<k>_us (the pulse width sent on channel k, 0 when it did not fire); `fesctl simulate
// cycling`'s crank_angle_rad is taken for angle_rad (it has no channel columns).
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fesctl/ident/dataset_csv.hpp"
#include "fesctl/model/angle_bins.hpp"
#include "fesctl/model/periodogram.hpp"
#include "fesctl/stim/virtual_static_interval.hpp"

namespace fesctl::sessions {

/// The specified static interval and latency T_L of one stimulation channel.
struct ChannelInterval {
  int channel = 0;
  std::string muscle;
  double start_rad = 0.0;
  double stop_rad = 0.0;
  double latency_s = 0.0;  ///< T_L of (4.4) as the pattern applied it (incl. the link's latency)
  std::string source;      ///< where it came from, e.g. "summary.json config.stimulation"
};

/// Channel `channel` as a session's summary document records it: config.stimulation's
/// channel list (latency_ms) or, when that is empty, the virtual subject's own pattern;
/// the link latency (link_latency_s) is added as the session's pattern added it. nullopt
/// when the document does not say (another session, an unknown subject file).
std::optional<ChannelInterval> channel_from_summary(const nlohmann::json& summary, int channel);

struct SmoothnessOptions {
  int bins = 24;                            ///< crank-angle bins of Fig. 4.17
  double from_s = 0.0;                      ///< analysed window [from_s, to_s] of the journal
  std::optional<double> to_s;               ///< default: to the end
  std::optional<ChannelInterval> interval;  ///< Fig. 4.19 is left out without one
};

struct CadenceHarmonic {
  int harmonic = 1;                   ///< 1: once, 2: twice the cadence frequency
  double expected_omega_rad_s = 0.0;  ///< harmonic * mean cadence in rad/s
  model::SpectralPeak peak;           ///< largest bin within ± half the cadence frequency of it
};

struct SmoothnessAnalysis {
  std::string journal;
  double Ts_s = 0.0;
  double from_s = 0.0;
  double to_s = 0.0;
  std::size_t samples = 0;
  double revolutions = 0.0;
  double mean_cadence_rpm = 0.0;
  double mean_cadence_rad_s = 0.0;
  double cadence_std_rpm = 0.0;       ///< after removing the drift: the ripple's RMS
  model::AngleBins by_angle;          ///< cadence_rpm by crank angle
  model::Periodogram spectrum;        ///< cadence_rpm, detrended
  double median_amplitude_rpm = 0.0;  ///< of the spectrum's bins (DC left out): the floor the peaks stand on
  std::vector<CadenceHarmonic> harmonics;  ///< 1x and 2x
  std::optional<ChannelInterval> interval;
  std::vector<stim::VirtualStaticInterval> cycles;  ///< with an interval only
  double mean_length_rad = 0.0;                     ///< mean virtual interval length (0 without cycles)
  double std_length_rad = 0.0;
};

/// Throws std::invalid_argument naming the journal and the missing column (listing those
/// found), an empty or too short window, a non-uniform time column, or an empty bin.
SmoothnessAnalysis analyze_smoothness(const ident::CsvTable& journal, const std::string& journal_name,
                                      const SmoothnessOptions& options);

nlohmann::json to_json(const SmoothnessAnalysis& a);

}  // namespace fesctl::sessions
