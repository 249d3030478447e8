// Files of the drop-foot ILC session: summary.json, strides.csv and the figures of
// Bild 2 / Bild 7 (stimulation profiles and foot angles per stride) plus convergence.
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "fesctl/report/gnuplot_renderer.hpp"
#include "fesctl/report/plot.hpp"
#include "fesctl/sessions/drop_foot/drop_foot_session.hpp"

namespace fesctl::sessions {

namespace {

nlohmann::json summary_json(const DropFootResult& r, const DropFootConfig& c, const SessionHeader& header) {
  nlohmann::json j;
  header.add_to(j);
  j["full_pass_length"] = r.full_pass_length;
  j["devices"] = r.devices;
  j["simulated"] = r.simulated;
  j["Ts_s"] = c.foot.Ts_s;
  j["seed"] = c.seed;
  j["first_profile_level"] = c.first_profile.level;
  j["config"] = drop_foot_config_to_json(c);  // the effective configuration, after command-line overrides
  j["first_full_stride"] = r.first_full_stride();
  j["full_from_stride"] = r.full_from_stride();
  if (r.full_pass_condition) j["full_pass_condition"] = r.full_pass_condition->to_json();
  j["model"] = {{"num", r.model.num},
                {"den", r.model.den},
                {"nk", r.model.nk},
                {"fit_percent", r.model.fit_percent},
                {"samples", r.model.samples},
                {"converged", r.model.converged},
                {"termination", ident::to_string(r.model.termination)},
                {"acceptance", r.model.acceptance.to_json()}};
  j["model_accepted"] = r.model.acceptance.accepted;
  j["stages"] = r.stages.to_json();
  j["all_tests_completed"] = r.stages.all_tests_completed();
  const DropFootDesign& d = r.design;
  j["design"] = {{"learning_matrix", d.learning_matrix}, {"lambda", d.lambda}, {"l1", d.l1},
                 {"l2", d.l2}, {"phase_lead", d.phase_lead}, {"gamma", d.gamma},
                 {"gamma_2norm", d.gamma_2norm}, {"best_lambda", d.best_lambda},
                 {"best_gamma", d.best_gamma}, {"monotone_lambda_max", d.monotone_lambda_max},
                 {"q_filter", c.learning.q_filter}, {"q_cutoff_hz", c.learning.q_cutoff_hz},
                 {"high_angle_weight", c.learning.high_angle_weight}};
  j["reference"] = r.reference;
  j["toe_contact_curve"] = r.toe_contact_curve;
  nlohmann::json strides = nlohmann::json::array();
  for (const DropFootStride& s : r.strides) {
    nlohmann::json js = {{"stride", s.stride},
                         {"pass_length", s.pass_length},
                         {"error_l1_measured", s.error_l1_measured},
                         {"error_l1_mpl", s.error_l1_mpl},
                         {"fatigue", s.fatigue},
                         {"profile", s.profile},
                         {"angle_measured", s.angle_measured},
                         {"angle_mpl", s.angle_mpl}};
    if (!r.simulated) {  // what only a simulated foot can tell is not made up on hardware
      js["error_l1_mpl"] = nullptr;
      js["fatigue"] = nullptr;
    }
    strides.push_back(js);
  }
  j["strides"] = strides;
  return j;
}

// Strides drawn in the profile/angle figures: the first four and the last one.
std::vector<std::size_t> shown_strides(std::size_t count) {
  std::vector<std::size_t> shown;
  for (std::size_t i = 0; i < count && i < 4; ++i) shown.push_back(i);
  if (count > 4) shown.push_back(count - 1);
  return shown;
}

std::vector<report::Figure> figures(const DropFootResult& r, const DropFootConfig& c) {
  const double Ts = c.foot.Ts_s;
  const int n = r.full_pass_length, phi = r.design.phase_lead;
  std::vector<double> t_swing;
  for (int k = 1; k <= n; ++k) t_swing.push_back(k * Ts);
  std::vector<double> t_profile;
  for (int i = 1; i <= n; ++i) t_profile.push_back((i - phi) * Ts);  // u_j(i) = u(i - phi)

  report::Panel angles;
  angles.title = "Foot angle per stride (Bild 2 / Bild 7): reference r, toe-contact curve c";
  angles.xlabel = "time in swing phase [s]";
  angles.ylabel = "normalised pitch angle";
  angles.y_range = std::make_pair(-0.2, 1.2);
  angles.series.push_back({"r", t_swing, r.reference, "lines", "#000000", 2.5, false});
  angles.series.push_back({"c (toes touch)", t_swing, r.toe_contact_curve, "lines", "#7f7f7f", 1.5, true});
  report::Panel profiles;
  profiles.title = fmt::format("Stimulation profiles u_j ({} {}, phase lead {} samples)",
                               r.design.learning_matrix,
                               r.design.learning_matrix == "diagonal"
                                   ? fmt::format("lambda = {}", r.design.lambda)
                                   : std::string(),
                               phi);
  profiles.xlabel = "time relative to swing start [s]";
  profiles.ylabel = "normalised pulse width";
  profiles.y_range = std::make_pair(0.0, 1.0);
  const char* colors[] = {"#d62728", "#ff7f0e", "#2ca02c", "#1f77b4", "#9467bd"};
  std::size_t color = 0;
  for (std::size_t i : shown_strides(r.strides.size())) {
    const DropFootStride& s = r.strides[i];
    const std::string col = colors[color++ % 5];
    std::vector<double> t_measured(t_swing.begin(), t_swing.begin() + s.pass_length);
    angles.series.push_back({fmt::format("y_{} (n = {})", s.stride, s.pass_length), t_measured,
                             s.angle_measured, "lines", col, 1.8, false});
    if (s.pass_length < n && s.angle_mpl.size() == static_cast<std::size_t>(n)) {
      std::vector<double> t_rest(t_swing.begin() + s.pass_length - 1, t_swing.end());
      std::vector<double> y_rest(s.angle_mpl.begin() + s.pass_length - 1, s.angle_mpl.end());
      angles.series.push_back({fmt::format("y_{} uncut (MPL)", s.stride), t_rest, y_rest, "lines",
                               col, 1.0, true});
    }
    profiles.series.push_back({fmt::format("u_{}", s.stride), t_profile, s.profile, "lines", col, 1.8, false});
  }
  report::Figure angle_figure{"angles", {angles}, 900, 480};
  report::Figure profile_figure{"profiles", {profiles}, 900, 420};

  std::vector<double> stride, pass_length, e_measured, e_mpl;
  for (const DropFootStride& s : r.strides) {
    stride.push_back(s.stride);
    pass_length.push_back(s.pass_length);
    e_measured.push_back(s.error_l1_measured);
    e_mpl.push_back(s.error_l1_mpl);
  }
  report::Panel lengths;
  lengths.title = fmt::format("Pass length n_j (full: {})", n);
  lengths.xlabel = "stride j";
  lengths.ylabel = "samples";
  lengths.y_range = std::make_pair(0.0, n + 2.0);
  lengths.series.push_back({"n_j", stride, pass_length, "linespoints", "#1f77b4", 1.5, false});
  report::Panel errors;
  errors.title = "Error 1-norms";
  errors.xlabel = "stride j";
  errors.ylabel = "||e||_1";
  errors.series.push_back({"||H_n e_j||_1 (measured)", stride, e_measured, "linespoints", "#d62728", 1.5, false});
  if (r.simulated)
    errors.series.push_back(
        {"||e_j||_1 (max pass length)", stride, e_mpl, "linespoints", "#2ca02c", 1.5, false});
  report::Figure convergence{"convergence", {lengths, errors}, 900, 600};
  return {angle_figure, profile_figure, convergence};
}

}  // namespace

DropFootOutputs write_drop_foot_outputs(const DropFootResult& result, const DropFootConfig& config,
                                        const std::string& out_dir, const SessionHeader& header, bool plots) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw std::runtime_error("cannot create output directory " + out_dir + ": " + ec.message());
  {
    std::ofstream csv(fs::path(out_dir) / "strides.csv");
    if (!csv) throw std::runtime_error("cannot write " + out_dir + "/strides.csv");
    csv << "stride,pass_length,error_l1_measured,error_l1_mpl,fatigue\n";
    for (const DropFootStride& s : result.strides)
      csv << (result.simulated
                  ? fmt::format("{},{},{:.6f},{:.6f},{:.6f}\n", s.stride, s.pass_length, s.error_l1_measured,
                                s.error_l1_mpl, s.fatigue)
                  : fmt::format("{},{},{:.6f},,\n", s.stride, s.pass_length, s.error_l1_measured));
    csv.close();  // a full disk shows when the buffer is written out
    if (!csv) throw std::runtime_error("cannot write " + out_dir + "/strides.csv (disk full or I/O error)");
  }
  DropFootOutputs out;
  if (plots && !result.strides.empty() && report::gnuplot_available()) {
    for (const report::Figure& f : figures(result, config)) {
      for (const char* format : {"svg", "png"}) {
        const std::string path = (fs::path(out_dir) / (f.name + "." + format)).string();
        report::render_figure(f, path, format);
        out.figures.push_back(path);
      }
    }
  }
  out.document = summary_json(result, config, header);
  out.document["figures"] = out.figures;
  write_summary(out.document, (fs::path(out_dir) / "summary.json").string());
  return out;
}

}  // namespace fesctl::sessions
