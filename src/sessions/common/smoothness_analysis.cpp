#include "fesctl/sessions/common/smoothness_analysis.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "fesctl/plants/subject_file.hpp"
#include "fesctl/stim/crank_angle.hpp"

namespace fesctl::sessions {

namespace {

std::vector<double> column(const ident::CsvTable& t, const std::string& journal, const std::string& name) {
  const int c = t.find(name);
  if (c < 0) {
    std::string found;
    for (const ident::SignalInfo& s : t.columns) found += (found.empty() ? "" : ", ") + s.name;
    throw std::invalid_argument(fmt::format("{}: no column '{}' (columns: {})", journal, name, found));
  }
  return t.data[static_cast<std::size_t>(c)];
}

std::vector<double> slice(const std::vector<double>& v, std::size_t first, std::size_t last) {
  return {v.begin() + static_cast<std::ptrdiff_t>(first), v.begin() + static_cast<std::ptrdiff_t>(last)};
}

}  // namespace

std::optional<ChannelInterval> channel_from_summary(const nlohmann::json& summary, int channel) {
  if (!summary.is_object() || channel < 0) return std::nullopt;
  const double link_s = summary.value("link_latency_s", 0.0);
  const nlohmann::json* stimulation = nullptr;
  if (summary.contains("config") && summary["config"].is_object() &&
      summary["config"].contains("stimulation"))
    stimulation = &summary["config"]["stimulation"];
  if (stimulation != nullptr && stimulation->contains("channel") && !(*stimulation)["channel"].empty()) {
    const nlohmann::json& list = (*stimulation)["channel"];
    if (static_cast<std::size_t>(channel) >= list.size()) return std::nullopt;
    const nlohmann::json& c = list[static_cast<std::size_t>(channel)];
    ChannelInterval ci;
    ci.channel = channel;
    ci.muscle = c.value("muscle", "");
    ci.start_rad = stim::wrap_angle(stim::deg_to_rad(c.at("start_deg").get<double>()));
    ci.stop_rad = stim::wrap_angle(stim::deg_to_rad(c.at("stop_deg").get<double>()));
    ci.latency_s = stimulation->value("latency_ms", 0.0) / 1000.0 + link_s;
    ci.source = "summary.json config.stimulation";
    return ci;
  }
  if (!summary.contains("subject") || !summary["subject"].is_string()) return std::nullopt;
  const std::string subject = summary["subject"].get<std::string>();
  try {
    const plants::VirtualSubject s = plants::load_subject(subject);
    for (const stim::ChannelSettings& c : s.pattern.channels) {
      if (c.channel != channel) continue;
      ChannelInterval ci;
      ci.channel = channel;
      ci.muscle = c.name;
      ci.start_rad = c.start_rad;
      ci.stop_rad = c.stop_rad;
      ci.latency_s = c.latency_s + link_s;
      ci.source = "summary.json subject " + subject;
      return ci;
    }
  } catch (const std::exception&) {
    return std::nullopt;  // a subject file that is not there any more: no interval
  }
  return std::nullopt;
}

SmoothnessAnalysis analyze_smoothness(const ident::CsvTable& journal, const std::string& journal_name,
                                      const SmoothnessOptions& options) {
  const std::vector<double> t_all = column(journal, journal_name, "t_s");
  // the sessions' journals say angle_rad, `fesctl simulate cycling` says crank_angle_rad
  const std::vector<double> angle_all =
      column(journal, journal_name,
             journal.find("angle_rad") < 0 && journal.find("crank_angle_rad") >= 0 ? "crank_angle_rad"
                                                                                   : "angle_rad");
  const std::vector<double> cadence_all = column(journal, journal_name, "cadence_rpm");
  if (!std::isfinite(options.from_s))
    throw std::invalid_argument(fmt::format("--from-s = {} must be finite", options.from_s));
  const double to_s = options.to_s.value_or(t_all.empty() ? 0.0 : t_all.back());
  if (!std::isfinite(to_s) || to_s <= options.from_s)
    throw std::invalid_argument(fmt::format("--to-s = {} must be after --from-s = {}", to_s, options.from_s));
  const auto first = static_cast<std::size_t>(
      std::lower_bound(t_all.begin(), t_all.end(), options.from_s - 1e-9) - t_all.begin());
  const auto last =
      static_cast<std::size_t>(std::upper_bound(t_all.begin(), t_all.end(), to_s + 1e-9) - t_all.begin());
  if (last < first + 16)
    throw std::invalid_argument(fmt::format("{}: {} samples in [{}, {}] s, need at least 16", journal_name,
                                            last > first ? last - first : 0, options.from_s, to_s));
  const std::vector<double> t = slice(t_all, first, last);
  const std::vector<double> angle = slice(angle_all, first, last);
  const std::vector<double> cadence = slice(cadence_all, first, last);
  const double Ts_s = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  for (std::size_t k = 1; k < t.size(); ++k)
    if (std::abs(t[k] - t[k - 1] - Ts_s) > 0.01 * Ts_s)
      throw std::invalid_argument(fmt::format("{}: line {}: time step {} s differs from the mean step {} s",
                                              journal_name, journal.line_numbers[first + k], t[k] - t[k - 1],
                                              Ts_s));

  SmoothnessAnalysis a;
  a.journal = journal_name;
  a.Ts_s = Ts_s;
  a.from_s = t.front();
  a.to_s = t.back();
  a.samples = t.size();
  a.revolutions = model::revolutions_covered(angle);
  double sum = 0.0;
  for (const double c : cadence) sum += c;
  a.mean_cadence_rpm = sum / static_cast<double>(cadence.size());
  a.mean_cadence_rad_s = stim::rpm_to_rad_s(a.mean_cadence_rpm);
  if (!(a.mean_cadence_rad_s > 0.0))
    throw std::invalid_argument(fmt::format("{}: mean cadence {} rpm: the crank does not turn forward",
                                            journal_name, a.mean_cadence_rpm));
  a.by_angle = model::bin_by_angle(angle, cadence, options.bins);
  a.spectrum = model::detrended_periodogram(cadence, Ts_s);
  double variance = 0.0;
  for (std::size_t b = 1; b < a.spectrum.power.size(); ++b) variance += a.spectrum.power[b];
  a.cadence_std_rpm = std::sqrt(variance);  // Parseval: the detrended record's mean square
  std::vector<double> amplitudes(a.spectrum.amplitude.begin() + 1, a.spectrum.amplitude.end());
  std::nth_element(amplitudes.begin(),
                   amplitudes.begin() + static_cast<std::ptrdiff_t>(amplitudes.size() / 2), amplitudes.end());
  a.median_amplitude_rpm = amplitudes[amplitudes.size() / 2];
  const double nyquist_rad_s = std::numbers::pi / Ts_s;
  for (int h = 1; h <= 2; ++h) {
    CadenceHarmonic ch;
    ch.harmonic = h;
    ch.expected_omega_rad_s = h * a.mean_cadence_rad_s;
    if (ch.expected_omega_rad_s >= nyquist_rad_s)
      throw std::invalid_argument(fmt::format(
          "{}: {} x the cadence frequency ({:.3g} rad/s) is above the Nyquist frequency {:.3g} rad/s",
          journal_name, h, ch.expected_omega_rad_s, nyquist_rad_s));
    ch.peak = model::largest_peak(a.spectrum, ch.expected_omega_rad_s - 0.5 * a.mean_cadence_rad_s,
                                  ch.expected_omega_rad_s + 0.5 * a.mean_cadence_rad_s);
    a.harmonics.push_back(ch);
  }
  if (options.interval) {
    a.interval = options.interval;
    const std::vector<double> pw = slice(
        column(journal, journal_name, fmt::format("pw_ch{}_us", options.interval->channel)), first, last);
    a.cycles = stim::virtual_static_intervals(t, angle, cadence, pw, options.interval->latency_s,
                                              options.interval->start_rad, options.interval->stop_rad);
    if (!a.cycles.empty()) {
      double s = 0.0, ss = 0.0;
      for (const stim::VirtualStaticInterval& c : a.cycles) s += c.length_rad;
      a.mean_length_rad = s / static_cast<double>(a.cycles.size());
      for (const stim::VirtualStaticInterval& c : a.cycles)
        ss += (c.length_rad - a.mean_length_rad) * (c.length_rad - a.mean_length_rad);
      if (a.cycles.size() > 1) a.std_length_rad = std::sqrt(ss / static_cast<double>(a.cycles.size() - 1));
    }
  }
  return a;
}

nlohmann::json to_json(const SmoothnessAnalysis& a) {
  nlohmann::json j;
  j["journal"] = a.journal;
  j["Ts_s"] = a.Ts_s;
  j["from_s"] = a.from_s;
  j["to_s"] = a.to_s;
  j["samples"] = a.samples;
  j["revolutions"] = a.revolutions;
  j["mean_cadence_rpm"] = a.mean_cadence_rpm;
  j["mean_cadence_rad_s"] = a.mean_cadence_rad_s;
  j["cadence_std_rpm"] = a.cadence_std_rpm;
  nlohmann::json deg = nlohmann::json::array();
  for (const double c : a.by_angle.centre_rad) deg.push_back(stim::rad_to_deg(c));
  j["by_angle"] = {{"centre_deg", deg},
                   {"mean_rpm", a.by_angle.mean},
                   {"std_rpm", a.by_angle.std_dev},
                   {"count", a.by_angle.count}};
  j["spectrum"] = {{"omega_rad_s", a.spectrum.omega_rad_s},
                   {"amplitude_rpm", a.spectrum.amplitude},
                   {"power_rpm2", a.spectrum.power}};
  j["median_amplitude_rpm"] = a.median_amplitude_rpm;
  nlohmann::json peaks = nlohmann::json::array();
  for (const CadenceHarmonic& h : a.harmonics)
    peaks.push_back({{"harmonic", h.harmonic},
                     {"expected_omega_rad_s", h.expected_omega_rad_s},
                     {"omega_rad_s", h.peak.omega_rad_s},
                     {"bin_amplitude_rpm", h.peak.bin_amplitude},
                     {"amplitude_rpm", h.peak.amplitude},
                     {"local_maximum", h.peak.local_maximum}});
  j["peaks"] = peaks;
  if (a.interval) {
    const ChannelInterval& ci = *a.interval;
    nlohmann::json cycles = nlohmann::json::array();
    for (const stim::VirtualStaticInterval& c : a.cycles)
      cycles.push_back({{"first_pulse_t_s", c.first_pulse_t_s},
                        {"last_pulse_t_s", c.last_pulse_t_s},
                        {"pulses", c.pulses},
                        {"start_deg", stim::rad_to_deg(c.start_rad)},
                        {"stop_deg", stim::rad_to_deg(c.stop_rad)},
                        {"length_deg", stim::rad_to_deg(c.length_rad)}});
    j["virtual_static"] = {
        {"channel", ci.channel},
        {"muscle", ci.muscle},
        {"latency_ms", ci.latency_s * 1000.0},
        {"source", ci.source},
        {"specified_start_deg", stim::rad_to_deg(ci.start_rad)},
        {"specified_stop_deg", stim::rad_to_deg(ci.stop_rad)},
        {"specified_length_deg", stim::rad_to_deg(stim::crank_interval_length(ci.start_rad, ci.stop_rad))},
        {"mean_length_deg", stim::rad_to_deg(a.mean_length_rad)},
        {"std_length_deg", stim::rad_to_deg(a.std_length_rad)},
        {"cycles", cycles}};
  } else {
    j["virtual_static"] = nullptr;
  }
  return j;
}

}  // namespace fesctl::sessions
