// fesctl design spec.toml [--json] [--at W ...] [--bode out.csv] [--plant-gain F ...]
// Polynomial 2-DOF controller design and analysis (Schauer thesis chapter 2) from a TOML spec
// (docs/design.md, examples/design/*.toml).
#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli_numbers.hpp"
#include "command_registry.hpp"
#include "design_json.hpp"
#include "fesctl/design/design.hpp"
#include "fesctl/design/design_json.hpp"
#include "fesctl/design/design_spec_toml.hpp"
#include "fesctl/design/polynomial_tools.hpp"
#include "finite_output.hpp"
#include "json_document.hpp"

namespace {

using namespace fesctl;

struct DesignArgs {
  std::string spec_path;
  bool json = false;
  std::vector<double> at_w;
  std::string bode_path;
  std::vector<double> plant_gains;
};

void write_bode(const design::Design& d, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::invalid_argument("--bode: cannot write '" + path + "'");
  const design::ClosedLoop loop(d.plant, d.rst);
  const double w_nyq = std::numbers::pi / d.plant.Ts_s();
  const int n = 600;
  out << "w_rad_s,S_abs,T_abs,W_abs,Sv_abs,Wv_abs,Tr_abs,Hr_abs,L_abs,L_phase_deg\n";
  for (int i = 0; i < n; ++i) {
    const double w = w_nyq * 1e-4 * std::pow(1e4, static_cast<double>(i) / (n - 1));
    const design::FrequencyPoint f = loop.at(w);
    const poly::Complex hr = d.H_r_num.at_frequency(w, d.plant.Ts_s()) / d.H_r_den.at_frequency(w, d.plant.Ts_s());
    out << fmt::format("{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", w, std::abs(f.S),
                       std::abs(f.T), std::abs(f.W), std::abs(f.Sv), std::abs(f.Wv), std::abs(f.Tr), std::abs(hr),
                       std::abs(f.L), std::arg(f.L) * 180.0 / std::numbers::pi);
  }
  out.close();  // a full disk shows when the buffer is written out
  if (!out) throw std::runtime_error("--bode: writing '" + path + "' failed (disk full or I/O error)");
}

void print_text(const design::DesignProblem& prob, const design::Design& d, const nlohmann::json& j) {
  const design::Analysis& an = *d.analysis;
  if (!prob.description.empty()) std::cout << prob.description << "\n";
  std::cout << fmt::format("method: {}   Ts = {} s   stable: {}\n", design::to_string(d.spec.method), d.plant.Ts_s(),
                           an.stable ? "yes" : "NO");
  std::cout << "R = " << d.rst.R.to_string() << "\nS = " << d.rst.S.to_string() << "\nT = " << d.rst.T.to_string()
            << "\nA_aw = " << d.rst.A_aw.to_string() << "\n";
  std::cout << fmt::format(
      "margins: gain {:.4g} (at {:.4g} rad/s), phase {:.4g} deg (at {:.4g} rad/s), delay {:.4g} s, max|S| {:.4g}\n",
      an.margins.gain, an.margins.w_phase_crossover_rad_s, an.margins.phase_deg, an.margins.w_gain_crossover_rad_s,
      an.margins.delay_s, an.margins.max_sensitivity);
  std::cout << "stable for gain factors " << fesctl::app::gain_interval_text(an.margins) << "\n";
  std::cout << fmt::format("reference step: rise {:.4g} s, overshoot {:.3g} %\n", an.reference_step.rise_time_s,
                           an.reference_step.overshoot_pct);
  for (const auto& e : j["at"])
    std::cout << fmt::format("at {:.4g} rad/s: |S| {:.4g}  |T| {:.4g}  |W| {:.4g}\n", e["w_rad_s"].get<double>(),
                             e["S"].get<double>(), e["T"].get<double>(), e["W"].get<double>());
  if (j.contains("repetitive")) {
    const auto& r = j["repetitive"];
    std::cout << fmt::format("repetitive: (2.68) {}  (worst ratio {:.4g}), periods to 10 %: {}\n",
                             r["stable"].get<bool>() ? "holds" : "FAILS", r["worst_ratio"].get<double>(),
                             r["periods_to_10pct"].is_null() ? std::string("never")
                                                             : std::to_string(r["periods_to_10pct"].get<int>()));
  }
  if (j.contains("robustness"))
    for (const auto& e : j["robustness"])
      std::cout << fmt::format("plant gain x{}: {}\n", e["plant_gain"].get<double>(),
                               e["stable"].get<bool>() ? "stable" : "UNSTABLE");
}

void run(const DesignArgs& a) {
  const design::DesignProblem prob = design::load_design_problem(a.spec_path);
  for (double w : a.at_w) {
    if (!(w >= 0.0) || !std::isfinite(w) || w > std::numbers::pi / prob.plant.Ts_s()) {
      throw std::invalid_argument(fmt::format("--at-rad-s {}: frequency must lie in [0, pi/Ts = {:.6g}] rad/s", w,
                                              std::numbers::pi / prob.plant.Ts_s()));
    }
  }
  for (double g : a.plant_gains)
    if (!(g > 0.0) || !std::isfinite(g)) throw std::invalid_argument(fmt::format("--plant-gain {}: must be > 0", g));
  const design::Design d = design::design_controller(prob.plant, prob.spec);
  const nlohmann::json j =
      fesctl::app::json_document("design", design::design_to_json(prob, d, a.at_w, a.plant_gains));
  if (!a.bode_path.empty()) write_bode(d, a.bode_path);
  if (a.json)
    fesctl::app::print_json(j);
  else print_text(prob, d, j);
}

const fesctl::app::CommandRegistrar registrar{"design", [](CLI::App& root) {
  auto args = std::make_shared<DesignArgs>();
  CLI::App* cmd = root.add_subcommand(
      "design", "Polynomial 2-DOF controller design (pole placement / LQG, reference model, plug-in repetitive "
                "control) with closed-loop analysis, from a TOML spec (see examples/design/)");
  cmd->add_option("spec", args->spec_path, "design spec (TOML): [plant], [controller], optional [repetitive]")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_flag("--json", args->json, "print the design and its analysis as JSON");
  fesctl::app::add_number(cmd, "--at-rad-s,--at", args->at_w,
                          "report |S|, |T|, |W|, |Sv|, |Wv| at these frequencies (rad/s)",
                          {.min = 0, .max = 1e6, .min_open = true});
  fesctl::app::add_path(cmd, "--bode", args->bode_path, "write frequency responses (CSV) to this file");
  fesctl::app::add_number(cmd, "--plant-gain", args->plant_gains,
                          "also check closed-loop stability with the plant gain multiplied by these factors",
                          {.min = 0, .max = 1e6, .min_open = true});
  cmd->callback([args] { run(*args); });
}};

}  // namespace
