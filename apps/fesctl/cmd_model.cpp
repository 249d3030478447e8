// fesctl model info: analysis of a discrete plant q^-nk B(q^-1)/A(q^-1) (thesis (2.1)-(2.3)):
// dc gain, MATLAB-stepinfo step metrics, dominant time constant, poles and zeros.
// fesctl model step: the step response samples (CSV or JSON).
// fesctl model bode: magnitude and unwrapped phase on a log grid up to the Nyquist frequency.
// fesctl model margins: gain, phase and delay margins and max |S| of the loop q^-nk B/A under
// unity negative feedback (thesis (2.16)-(2.20); the design module's analysis).
#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli_numbers.hpp"
#include "command_registry.hpp"
#include "design_json.hpp"
#include "fesctl/design/closed_loop.hpp"
#include "fesctl/design/design_json.hpp"
#include "fesctl/model/frequency_response.hpp"
#include "fesctl/model/step_info.hpp"
#include "fesctl/model/step_info_json.hpp"
#include "fesctl/model/transfer_function.hpp"
#include "fesctl/poly/polynomial.hpp"
#include "finite_output.hpp"
#include "json_document.hpp"

namespace {

using fesctl::app::add_number;
using fesctl::app::json_document;
using fesctl::app::kMaxDelaySamples;
using fesctl::app::kMaxPoints;
using fesctl::app::kMaxSamples;
using fesctl::app::kSampleTimeBounds_s;
using fesctl::model::TransferFunction;
using fesctl::poly::Complex;
using fesctl::poly::Polynomial;

struct ModelArgs {
  std::string num;
  std::string den = "1";
  int nk = 0;
  double Ts_s = 0.05;
  std::optional<int> samples;  ///< absent: until settled (stable models only)
  int points = 50;
  double omega_min_rad_s = 0.01;
  bool json = false;
};

Polynomial parse_option(const std::string& option, const std::string& text) {
  try {
    return Polynomial::parse(text);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(option + ": " + e.what());
  }
}

TransferFunction make_model(const ModelArgs& a) {
  if (!std::isfinite(a.Ts_s) || !(a.Ts_s > 0.0)) {
    throw std::invalid_argument(fmt::format("--Ts-s = {} must be a positive sample time in s", a.Ts_s));
  }
  if (a.nk < 0) throw std::invalid_argument(fmt::format("--nk = {} must be >= 0", a.nk));
  const Polynomial B = parse_option("--num", a.num);
  const Polynomial A = parse_option("--den", a.den);
  if (A[0] == 0.0) throw std::invalid_argument("--den: first coefficient a_0 must not be 0 (\"" + a.den + "\")");
  if (B.is_zero()) throw std::invalid_argument("--num: numerator \"" + a.num + "\" is zero");
  return TransferFunction(B, A, a.nk, a.Ts_s);
}

nlohmann::json complex_list(const std::vector<Complex>& v) {
  nlohmann::json out = nlohmann::json::array();
  for (const Complex& z : v) out.push_back({{"re", z.real()}, {"im", z.imag()}});
  return out;
}

std::string complex_text(const Complex& z) {
  if (z.imag() == 0.0) return fmt::format("{:.6g}", z.real());
  return fmt::format("{:.6g} {} {:.6g}j", z.real(), z.imag() < 0 ? "-" : "+", std::abs(z.imag()));
}

void run_info(const ModelArgs& a) {
  const TransferFunction G = make_model(a);
  const std::vector<Complex> poles = G.poles();
  const std::vector<Complex> zeros = G.zeros();
  const bool stable = G.is_stable();
  std::optional<double> dc_gain, tau;
  std::optional<fesctl::model::StepInfo> info;
  std::string note;
  if (G.A().sum() != 0.0) dc_gain = G.dc_gain();
  if (stable) {
    tau = fesctl::model::dominant_time_constant_s(G);
    info = fesctl::model::step_info(G);
  } else {
    note = "model is not stable: no step-response metrics";
  }
  if (a.json) {
    nlohmann::json out = json_document("model info");
    out["num"] = G.B().coeffs();
    out["den"] = G.A().coeffs();
    out["nk"] = G.nk();
    out["Ts_s"] = G.Ts_s();
    out["delay_s"] = G.nk() * G.Ts_s();
    out["stable"] = stable;
    out["dc_gain"] = dc_gain ? nlohmann::json(*dc_gain) : nlohmann::json(nullptr);
    out["time_constant_s"] = tau ? nlohmann::json(*tau) : nlohmann::json(nullptr);
    if (info) {
      out.update(fesctl::model::to_json(*info));
    } else {
      for (const char* k : {"rise_time_s", "settling_time_s", "overshoot_pct", "undershoot_pct", "peak", "peak_time_s"})
        out[k] = nullptr;
      out["note"] = note;
    }
    out["poles"] = complex_list(poles);
    out["zeros"] = complex_list(zeros);
    fesctl::app::print_json(out);
    return;
  }
  auto opt = [](const std::optional<double>& v, const char* unit) {
    return v ? fmt::format("{:.6g}{}", *v, unit) : std::string("-");
  };
  std::cout << fmt::format("model           q^-{} ({}) / ({}), Ts = {} s\n", G.nk(), G.B().to_string(),
                           G.A().to_string(), G.Ts_s());
  std::cout << fmt::format("stable          {}\n", stable ? "yes" : "no");
  std::cout << fmt::format("dc gain         {}\n", opt(dc_gain, ""));
  std::cout << fmt::format("time constant   {}   (dominant pole, -Ts/ln|p|)\n", opt(tau, " s"));
  if (info) {
    std::cout << fmt::format("rise time       {:.4f} s   (10-90 %)\n", info->rise_time_s);
    std::cout << fmt::format("settling time   {:.4f} s   (2 %)\n", info->settling_time_s);
    std::cout << fmt::format("overshoot       {:.3f} %\n", info->overshoot_pct);
    std::cout << fmt::format("peak            {:.6g} at {:.4f} s\n", info->peak, info->peak_time_s);
  } else {
    std::cout << note << '\n';
  }
  std::cout << fmt::format("delay           {} samples = {:.4g} s\n", G.nk(), G.nk() * G.Ts_s());
  std::cout << "poles          ";
  if (poles.empty()) std::cout << " none";
  for (const Complex& p : poles) std::cout << ' ' << complex_text(p);
  std::cout << "\nzeros          ";
  if (zeros.empty()) std::cout << " none";
  for (const Complex& z : zeros) std::cout << ' ' << complex_text(z);
  std::cout << '\n';
}

void run_step(const ModelArgs& a) {
  const TransferFunction G = make_model(a);
  int n = 0;
  if (a.samples) {
    n = *a.samples;
  } else {
    if (!G.is_stable()) throw std::invalid_argument("--samples is required for an unstable model");
    n = fesctl::model::step_horizon(G);
  }
  const std::vector<double> y = G.step_response(n);
  fesctl::app::require_finite_samples(y, "model step: the step response");
  if (a.json) {
    nlohmann::json out = json_document("model step");
    out["Ts_s"] = G.Ts_s();
    out["y"] = y;
    fesctl::app::print_json(out, -1);
    return;
  }
  std::cout << "t_s,y\n";
  for (std::size_t k = 0; k < y.size(); ++k)
    std::cout << fmt::format("{:.6g},{:.10g}\n", static_cast<double>(k) * G.Ts_s(), y[k]);
}

void run_bode(const ModelArgs& a) {
  const TransferFunction G = make_model(a);
  const double nyquist = 3.141592653589793 / G.Ts_s();
  if (!(a.omega_min_rad_s > 0.0) || !(a.omega_min_rad_s < nyquist)) {
    throw std::invalid_argument(
        fmt::format("--omega-min-rad-s = {} must lie in (0, pi/Ts = {:.6g}) rad/s", a.omega_min_rad_s, nyquist));
  }
  const std::vector<fesctl::model::FrequencyPoint> f =
      fesctl::model::frequency_response(G, fesctl::model::log_frequency_grid(a.omega_min_rad_s, nyquist, a.points));
  if (a.json) {
    nlohmann::json points = nlohmann::json::array();
    for (const auto& p : f)
      points.push_back({{"omega_rad_s", p.omega_rad_s}, {"magnitude", p.magnitude}, {"magnitude_db", p.magnitude_db},
                        {"phase_deg", p.phase_deg}});
    nlohmann::json out = json_document("model bode");
    out["Ts_s"] = G.Ts_s();
    out["points"] = points;
    fesctl::app::require_finite(out, "model bode");
    fesctl::app::print_json(out);
    return;
  }
  std::cout << "omega_rad_s,magnitude_db,phase_deg\n";
  for (const auto& p : f) std::cout << fmt::format("{:.6g},{:.6g},{:.6g}\n", p.omega_rad_s, p.magnitude_db, p.phase_deg);
}

void run_margins(const ModelArgs& a) {
  const TransferFunction L = make_model(a);
  const fesctl::design::Margins m = fesctl::design::unity_feedback_margins(L);
  if (a.json) {
    nlohmann::json out = json_document("model margins");
    out["num"] = L.B().coeffs();
    out["den"] = L.A().coeffs();
    out["nk"] = L.nk();
    out["Ts_s"] = L.Ts_s();
    out.update(fesctl::design::to_json(m));
    fesctl::app::print_json(out);
    return;
  }
  auto margin = [](double v, const char* unit, double w) {
    return std::isfinite(v) ? fmt::format("{:.6g}{} at {:.6g} rad/s", v, unit, w) : std::string("none (no crossover)");
  };
  std::cout << fmt::format("loop            q^-{} ({}) / ({}), Ts = {} s, unity negative feedback\n", L.nk(),
                           L.B().to_string(), L.A().to_string(), L.Ts_s());
  std::cout << fmt::format("gain margin     {}\n", margin(m.gain, "", m.w_phase_crossover_rad_s));
  std::cout << fmt::format("phase margin    {}\n", margin(m.phase_deg, " deg", m.w_gain_crossover_rad_s));
  std::cout << fmt::format("delay margin    {}\n",
                           std::isfinite(m.delay_s) ? fmt::format("{:.6g} s", m.delay_s) : std::string("none"));
  std::cout << fmt::format("max |S|         {:.6g} at {:.6g} rad/s\n", m.max_sensitivity, m.w_max_sensitivity_rad_s);
  std::cout << "stable for gain  " << fesctl::app::gain_interval_text(m) << '\n';
}

void add_model_options(CLI::App* cmd, ModelArgs& args) {
  cmd->add_option("--num", args.num, "numerator B(q^-1), lowest power of q^-1 first, e.g. \"0.0035\"")->required();
  cmd->add_option("--den", args.den, "denominator A(q^-1), lowest power first, e.g. \"1 -0.985\"")
      ->capture_default_str();
  add_number(cmd, "--nk", args.nk, "input delay in samples (q^-nk)", {.min = 0, .max = kMaxDelaySamples})
      ->capture_default_str();
  add_number(cmd, "--Ts-s,--Ts", args.Ts_s, "sample time in s", kSampleTimeBounds_s)->capture_default_str();
  cmd->add_flag("--json", args.json, "print JSON");
}

const fesctl::app::CommandRegistrar registrar{"model", [](CLI::App& root) {
  CLI::App* model = root.add_subcommand("model", "Discrete transfer-function models q^-nk B/A");
  model->require_subcommand(1);
  auto info_args = std::make_shared<ModelArgs>();
  CLI::App* info = model->add_subcommand(
      "info", "dc gain, 10-90 % rise time, 2 % settling time, overshoot, time constant, poles and zeros");
  add_model_options(info, *info_args);
  info->callback([info_args] { run_info(*info_args); });

  auto step_args = std::make_shared<ModelArgs>();
  CLI::App* step = model->add_subcommand("step", "unit step response samples (CSV t_s,y or JSON)");
  add_model_options(step, *step_args);
  add_number(step, "--samples", step_args->samples, "number of samples (default: until settled)",
             {.min = 1, .max = kMaxSamples});
  step->callback([step_args] { run_step(*step_args); });

  auto bode_args = std::make_shared<ModelArgs>();
  CLI::App* bode = model->add_subcommand("bode", "frequency response (dB, unwrapped phase) up to pi/Ts (CSV or JSON)");
  add_model_options(bode, *bode_args);
  add_number(bode, "--points", bode_args->points, "number of log-spaced frequencies",
             {.min = 2, .max = kMaxPoints})
      ->capture_default_str();
  add_number(bode, "--omega-min-rad-s,--omega-min", bode_args->omega_min_rad_s, "lowest frequency in rad/s",
             {.min = 0, .min_open = true})
      ->capture_default_str();
  bode->callback([bode_args] { run_bode(*bode_args); });

  auto margins_args = std::make_shared<ModelArgs>();
  CLI::App* margins = model->add_subcommand(
      "margins", "gain, phase and delay margins and max |S| of the loop L = q^-nk B/A under unity negative feedback");
  add_model_options(margins, *margins_args);
  margins->callback([margins_args] { run_margins(*margins_args); });
}};

}  // namespace
