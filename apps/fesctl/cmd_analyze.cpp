// fesctl analyze smoothness: motion smoothness of a recorded cycling journal (thesis
// §4.6.2): cadence by crank angle (Fig. 4.17), the detrended cadence spectrum with its
// peaks at once and twice the cadence (Fig. 4.18), and the "virtual" static interval of
// one channel per cycle (Fig. 4.19). Works on any session's logs/<test>.csv.
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "cli_numbers.hpp"
#include "command_registry.hpp"
#include "fesctl/ident/dataset_csv.hpp"
#include "fesctl/report/gnuplot_renderer.hpp"
#include "fesctl/report/plot.hpp"
#include "fesctl/sessions/common/session_document.hpp"
#include "fesctl/sessions/common/smoothness_analysis.hpp"
#include "fesctl/stim/crank_angle.hpp"
#include "finite_output.hpp"
#include "json_document.hpp"

namespace {

namespace fs = std::filesystem;
using fesctl::sessions::ChannelInterval;
using fesctl::sessions::SmoothnessAnalysis;

struct SmoothnessArgs {
  std::string journal;
  std::string out;
  int bins = 24;
  double from_s = 0.0;
  std::optional<double> to_s;
  int channel = 0;
  std::optional<double> latency_ms;
  std::optional<double> start_deg;
  std::optional<double> stop_deg;
  std::string summary;
  bool json = false;
};

/// The channel's interval and T_L: the options first, then the session summary beside the
/// journal (<session>/summary.json for <session>/logs/<test>.csv).
std::optional<ChannelInterval> resolve_interval(const SmoothnessArgs& a, std::string& note) {
  if (a.start_deg.has_value() != a.stop_deg.has_value())
    throw std::invalid_argument("--start-deg and --stop-deg must be given together");
  if (a.channel < 0) throw std::invalid_argument(fmt::format("--channel = {} must be >= 0", a.channel));
  std::optional<ChannelInterval> from_summary;
  fs::path summary = a.summary.empty() ? fs::path(a.journal).parent_path().parent_path() / "summary.json"
                                       : fs::path(a.summary);
  if (fs::exists(summary)) {
    std::ifstream in(summary);
    nlohmann::json doc = nlohmann::json::parse(in, nullptr, false);
    if (doc.is_discarded()) throw std::invalid_argument(summary.string() + ": not a JSON document");
    from_summary = fesctl::sessions::channel_from_summary(doc, a.channel);
  } else if (!a.summary.empty()) {
    throw std::invalid_argument("--summary " + a.summary + ": no such file");
  }
  ChannelInterval ci;
  if (from_summary) ci = *from_summary;
  ci.channel = a.channel;
  if (a.start_deg) {
    for (const double d : {*a.start_deg, *a.stop_deg})
      if (d < 0.0 || d > 360.0)
        throw std::invalid_argument(fmt::format("--start-deg/--stop-deg = {} must be in [0, 360]", d));
    ci.start_rad = fesctl::stim::wrap_angle(fesctl::stim::deg_to_rad(*a.start_deg));
    ci.stop_rad = fesctl::stim::wrap_angle(fesctl::stim::deg_to_rad(*a.stop_deg));
    ci.source = "options";
  }
  if (a.latency_ms) {
    if (*a.latency_ms < 0.0)
      throw std::invalid_argument(fmt::format("--latency-ms = {} must be >= 0", *a.latency_ms));
    ci.latency_s = *a.latency_ms / 1000.0;
    ci.source = from_summary && !a.start_deg ? ci.source + ", --latency-ms" : "options";
  }
  if (!from_summary && (!a.start_deg || !a.latency_ms)) {
    note = fmt::format(
        "no virtual static intervals: {} does not give channel {}'s interval and latency "
        "(give --start-deg, --stop-deg and --latency-ms)",
        summary.string(), a.channel);
    return std::nullopt;
  }
  return ci;
}

using fesctl::report::Figure;
using fesctl::report::Panel;
using fesctl::report::Series;

Panel panel(std::string title, std::string xlabel, std::string ylabel) {
  Panel p;
  p.title = std::move(title);
  p.xlabel = std::move(xlabel);
  p.ylabel = std::move(ylabel);
  return p;
}

Series series(std::string title, std::vector<double> x, std::vector<double> y, std::string style,
              std::string color, bool dashed = false) {
  Series s;
  s.title = std::move(title);
  s.x = std::move(x);
  s.y = std::move(y);
  s.style = std::move(style);
  s.color = std::move(color);
  s.dashed = dashed;
  if (dashed) s.line_width = 1.0;
  return s;
}

Figure figure(std::string name) {
  Figure f;
  f.name = std::move(name);
  return f;
}

void write_figures(const SmoothnessAnalysis& s, const std::string& dir) {
  using fesctl::stim::rad_to_deg;
  std::vector<double> deg, lo, hi;
  for (std::size_t b = 0; b < s.by_angle.mean.size(); ++b) {
    deg.push_back(rad_to_deg(s.by_angle.centre_rad[b]));
    lo.push_back(s.by_angle.mean[b] - s.by_angle.std_dev[b]);
    hi.push_back(s.by_angle.mean[b] + s.by_angle.std_dev[b]);
  }
  Figure by_angle = figure("smoothness_by_angle");
  Panel p =
      panel(fmt::format("Cadence by crank angle over {:.1f} rotations (thesis Fig. 4.17)", s.revolutions),
            "crank angle (deg)", "cadence (rpm)");
  p.x_range = std::pair{0.0, 360.0};
  p.series.push_back(series("mean", deg, s.by_angle.mean, "linespoints", "#1f77b4"));
  p.series.push_back(series("mean - std", deg, lo, "lines", "#7f7f7f", true));
  p.series.push_back(series("mean + std", deg, hi, "lines", "#7f7f7f", true));
  by_angle.panels.push_back(p);

  Figure spectrum = figure("smoothness_spectrum");
  Panel q = panel("Cadence power spectrum after removing mean and drift (thesis Fig. 4.18)",
                  "frequency (rad/s)", "power (rpm^2)");
  q.series.push_back(series("power", s.spectrum.omega_rad_s, s.spectrum.power, "lines", "#1f77b4"));
  for (const fesctl::sessions::CadenceHarmonic& h : s.harmonics)
    q.x_markers.push_back(h.expected_omega_rad_s);
  q.x_range = std::pair{0.0, 3.0 * s.mean_cadence_rad_s};
  spectrum.panels.push_back(q);

  std::vector<Figure> figures{by_angle, spectrum};
  if (s.interval && !s.cycles.empty()) {
    std::vector<double> j, start, stop, length, spec_start, spec_stop, spec_length;
    const double spec_len =
        rad_to_deg(fesctl::stim::crank_interval_length(s.interval->start_rad, s.interval->stop_rad));
    for (std::size_t c = 0; c < s.cycles.size(); ++c) {
      j.push_back(static_cast<double>(c + 1));
      start.push_back(rad_to_deg(s.cycles[c].start_rad));
      stop.push_back(rad_to_deg(s.cycles[c].stop_rad));
      length.push_back(rad_to_deg(s.cycles[c].length_rad));
      spec_start.push_back(rad_to_deg(s.interval->start_rad));
      spec_stop.push_back(rad_to_deg(s.interval->start_rad) + spec_len);
      spec_length.push_back(spec_len);
    }
    Figure f = figure("smoothness_virtual_intervals");
    f.height_px = 560;
    Panel upper = panel(fmt::format("\"Virtual\" static interval of channel {} {} (thesis Fig. 4.19)",
                                    s.interval->channel, s.interval->muscle),
                        "cycle j", "crank angle (deg)");
    upper.series.push_back(series("virtual start", j, start, "linespoints", "#1f77b4"));
    upper.series.push_back(series("virtual stop", j, stop, "linespoints", "#d62728"));
    upper.series.push_back(series("specified start", j, spec_start, "lines", "#1f77b4", true));
    upper.series.push_back(series("specified stop", j, spec_stop, "lines", "#d62728", true));
    Panel lower = panel("Interval length", "cycle j", "length (deg)");
    lower.series.push_back(series("virtual", j, length, "linespoints", "#2ca02c"));
    lower.series.push_back(series("specified", j, spec_length, "lines", "#7f7f7f", true));
    lower.y_range = std::pair{0.0, 1.1 * std::max(spec_len, *std::max_element(length.begin(), length.end()))};
    f.panels = {upper, lower};
    figures.push_back(f);
  }
  for (const Figure& f : figures) fesctl::report::render_figure(f, dir + "/" + f.name + ".svg", "svg");
}

void run_smoothness(const SmoothnessArgs& a) {
  if (a.bins < 1) throw std::invalid_argument(fmt::format("--bins = {} must be >= 1", a.bins));
  fesctl::sessions::SmoothnessOptions o;
  o.bins = a.bins;
  o.from_s = a.from_s;
  o.to_s = a.to_s;
  std::string note;
  o.interval = resolve_interval(a, note);
  if (!fs::exists(a.journal)) throw std::invalid_argument(a.journal + ": no such journal file");
  const fesctl::ident::CsvTable table = fesctl::ident::read_csv_table(a.journal);
  const SmoothnessAnalysis s = fesctl::sessions::analyze_smoothness(table, a.journal, o);
  nlohmann::json doc = fesctl::app::json_document("analyze smoothness", to_json(s));
  fesctl::app::require_finite(doc, "analyze smoothness");
  if (!note.empty()) doc["note"] = note;
  std::string plots_note;
  if (!a.out.empty()) {
    fs::create_directories(a.out);
    fesctl::sessions::write_summary(doc, a.out + "/smoothness.json");
    if (fesctl::report::gnuplot_available()) {
      write_figures(s, a.out);
    } else {
      plots_note = "gnuplot is not installed: no figures (apt-get install gnuplot-nox)";
    }
  }
  if (a.json) {
    fesctl::app::print_json(doc);
    return;
  }
  std::cout << fmt::format("journal          {}  [{:.2f}, {:.2f}] s, {} samples, Ts = {} s\n", s.journal,
                           s.from_s, s.to_s, s.samples, s.Ts_s);
  std::cout << fmt::format("rotations        {:.1f}\n", s.revolutions);
  std::cout << fmt::format(
      "mean cadence     {:.2f} rpm = {:.3f} rad/s; ripple RMS {:.3f} rpm (mean and drift removed)\n",
      s.mean_cadence_rpm, s.mean_cadence_rad_s, s.cadence_std_rpm);
  double max_std = 0.0;
  for (const double d : s.by_angle.std_dev) max_std = std::max(max_std, d);
  const auto [mn, mx] = std::minmax_element(s.by_angle.mean.begin(), s.by_angle.mean.end());
  std::cout << fmt::format("by crank angle   {} bins: mean {:.2f} .. {:.2f} rpm, largest std {:.3f} rpm\n",
                           s.by_angle.mean.size(), *mn, *mx, max_std);
  for (const fesctl::sessions::CadenceHarmonic& h : s.harmonics)
    std::cout << fmt::format("peak {}x cadence  {:.3f} rad/s (expected {:.3f}), amplitude {:.3f} rpm{}\n",
                             h.harmonic, h.peak.omega_rad_s, h.expected_omega_rad_s, h.peak.amplitude,
                             h.peak.local_maximum ? "" : " (not a local maximum)");
  std::cout << fmt::format("spectrum floor   median amplitude {:.4f} rpm\n", s.median_amplitude_rpm);
  if (s.interval) {
    const ChannelInterval& ci = *s.interval;
    using fesctl::stim::rad_to_deg;
    std::cout << fmt::format(
        "channel {} {}  specified {:.1f}-{:.1f} deg ({:.1f} deg), T_L = {:.1f} ms ({})\n", ci.channel,
        ci.muscle, rad_to_deg(ci.start_rad), rad_to_deg(ci.stop_rad),
        rad_to_deg(fesctl::stim::crank_interval_length(ci.start_rad, ci.stop_rad)), ci.latency_s * 1e3,
        ci.source);
    std::cout << fmt::format("virtual static   {} cycles: length {:.1f} ± {:.1f} deg\n", s.cycles.size(),
                             rad_to_deg(s.mean_length_rad), rad_to_deg(s.std_length_rad));
  }
  if (!note.empty()) std::cout << note << '\n';
  if (!plots_note.empty()) std::cout << plots_note << '\n';
  if (!a.out.empty()) std::cout << fmt::format("written          {}/smoothness.json and figures\n", a.out);
}

const fesctl::app::CommandRegistrar registrar{
    "analyze", [](CLI::App& root) {
      CLI::App* analyze = root.add_subcommand("analyze", "Analyses of recorded session journals");
      analyze->require_subcommand(1);
      auto args = std::make_shared<SmoothnessArgs>();
      CLI::App* smooth = analyze->add_subcommand(
          "smoothness", "Cycling motion smoothness of a journal (thesis §4.6.2, Figs. 4.17-4.19)");
      fesctl::app::add_path(smooth, "journal", args->journal, "a session journal, e.g. OUT/logs/dr.csv")
          ->required();
      fesctl::app::add_path(smooth, "--out", args->out,
                            "directory for smoothness.json and the figures (SVG)");
      using fesctl::app::add_number;
      add_number(smooth, "--bins", args->bins, "crank-angle bins of the cadence-by-angle plot",
                 {.min = 1, .max = 3600})
          ->capture_default_str();
      add_number(smooth, "--from-s", args->from_s, "start of the analysed window in s",
                 {.min = 0, .max = 1e7})
          ->capture_default_str();
      add_number(smooth, "--to-s", args->to_s,
                 "end of the analysed window in s (default: end of the journal)",
                 {.min = 0, .max = 1e7, .min_open = true});
      add_number(smooth, "--channel", args->channel, "stimulation channel of the virtual static intervals",
                 {.min = 0, .max = 63})
          ->capture_default_str();
      add_number(smooth, "--latency-ms", args->latency_ms, "T_L in ms (default: from the session summary)",
                 {.min = 0, .max = 10000});
      add_number(smooth, "--start-deg", args->start_deg,
                 "specified static start angle (default: from the summary)", {.min = -360, .max = 720});
      add_number(smooth, "--stop-deg", args->stop_deg,
                 "specified static stop angle (default: from the summary)", {.min = -360, .max = 720});
      fesctl::app::add_path(smooth, "--summary", args->summary,
                            "session summary (default: <journal dir>/../summary.json)");
      smooth->add_flag("--json", args->json, "print JSON");
      smooth->callback([args] { run_smoothness(*args); });
    }};

}  // namespace
