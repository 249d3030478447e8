// fesctl model info: analysis of a discrete plant q^-nk B(q^-1)/A(q^-1) (thesis (2.1)-(2.3)):
// dc gain, MATLAB-stepinfo step metrics, dominant time constant, poles and zeros.
// fesctl model step: the step response samples (CSV or JSON).
// fesctl model bode: magnitude and unwrapped phase on a log grid up to the Nyquist frequency.
#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "command_registry.hpp"
#include "fesctl/model/frequency_response.hpp"
#include "fesctl/model/step_info.hpp"
#include "fesctl/model/transfer_function.hpp"
#include "fesctl/poly/polynomial.hpp"

namespace {

using fesctl::model::TransferFunction;
using fesctl::poly::Complex;
using fesctl::poly::Polynomial;

struct ModelArgs {
  std::string num;
  std::string den = "1";
  int nk = 0;
  double Ts_s = 0.05;
  int samples = 0;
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
    throw std::invalid_argument(fmt::format("--Ts = {} must be a positive sample time in s", a.Ts_s));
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
    nlohmann::json out;
    out["num"] = G.B().coeffs();
    out["den"] = G.A().coeffs();
    out["nk"] = G.nk();
    out["Ts_s"] = G.Ts_s();
    out["delay_s"] = G.nk() * G.Ts_s();
    out["stable"] = stable;
    out["dc_gain"] = dc_gain ? nlohmann::json(*dc_gain) : nlohmann::json(nullptr);
    out["time_constant_s"] = tau ? nlohmann::json(*tau) : nlohmann::json(nullptr);
    if (info) {
      out["rise_time_s"] = info->rise_time_s;
      out["settling_time_s"] = info->settling_time_s;
      out["overshoot_pct"] = info->overshoot_pct;
      out["undershoot_pct"] = info->undershoot_pct;
      out["peak"] = info->peak;
      out["peak_time_s"] = info->peak_time_s;
    } else {
      for (const char* k : {"rise_time_s", "settling_time_s", "overshoot_pct", "undershoot_pct", "peak", "peak_time_s"})
        out[k] = nullptr;
      out["note"] = note;
    }
    out["poles"] = complex_list(poles);
    out["zeros"] = complex_list(zeros);
    std::cout << out.dump(2) << '\n';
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
  if (a.samples < 0) throw std::invalid_argument(fmt::format("--samples = {} must be >= 0", a.samples));
  int n = a.samples;
  if (n == 0) {
    if (!G.is_stable()) throw std::invalid_argument("--samples is required for an unstable model");
    n = fesctl::model::step_horizon(G);
  }
  const std::vector<double> y = G.step_response(n);
  if (a.json) {
    nlohmann::json out;
    out["Ts_s"] = G.Ts_s();
    out["y"] = y;
    std::cout << out.dump() << '\n';
    return;
  }
  std::cout << "t_s,y\n";
  for (std::size_t k = 0; k < y.size(); ++k)
    std::cout << fmt::format("{:.6g},{:.10g}\n", static_cast<double>(k) * G.Ts_s(), y[k]);
}

void run_bode(const ModelArgs& a) {
  const TransferFunction G = make_model(a);
  if (a.points < 2) throw std::invalid_argument(fmt::format("--points = {} must be >= 2", a.points));
  const double nyquist = 3.141592653589793 / G.Ts_s();
  if (!(a.omega_min_rad_s > 0.0) || !(a.omega_min_rad_s < nyquist)) {
    throw std::invalid_argument(
        fmt::format("--omega-min = {} rad/s must lie in (0, pi/Ts = {:.6g})", a.omega_min_rad_s, nyquist));
  }
  const std::vector<fesctl::model::FrequencyPoint> f =
      fesctl::model::frequency_response(G, fesctl::model::log_frequency_grid(a.omega_min_rad_s, nyquist, a.points));
  if (a.json) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& p : f)
      out.push_back({{"omega_rad_s", p.omega_rad_s}, {"magnitude", p.magnitude}, {"magnitude_db", p.magnitude_db},
                     {"phase_deg", p.phase_deg}});
    std::cout << out.dump(2) << '\n';
    return;
  }
  std::cout << "omega_rad_s,magnitude_db,phase_deg\n";
  for (const auto& p : f) std::cout << fmt::format("{:.6g},{:.6g},{:.6g}\n", p.omega_rad_s, p.magnitude_db, p.phase_deg);
}

void add_model_options(CLI::App* cmd, ModelArgs& args) {
  cmd->add_option("--num", args.num, "numerator B(q^-1), lowest power of q^-1 first, e.g. \"0.0035\"")->required();
  cmd->add_option("--den", args.den, "denominator A(q^-1), lowest power first, e.g. \"1 -0.985\"")
      ->capture_default_str();
  cmd->add_option("--nk", args.nk, "input delay in samples (q^-nk)")->capture_default_str();
  cmd->add_option("--Ts", args.Ts_s, "sample time in s")->capture_default_str();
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
  step->add_option("--samples", step_args->samples, "number of samples (default: until settled)");
  step->callback([step_args] { run_step(*step_args); });

  auto bode_args = std::make_shared<ModelArgs>();
  CLI::App* bode = model->add_subcommand("bode", "frequency response (dB, unwrapped phase) up to pi/Ts (CSV or JSON)");
  add_model_options(bode, *bode_args);
  bode->add_option("--points", bode_args->points, "number of log-spaced frequencies")->capture_default_str();
  bode->add_option("--omega-min", bode_args->omega_min_rad_s, "lowest frequency in rad/s")->capture_default_str();
  bode->callback([bode_args] { run_bode(*bode_args); });
}};

}  // namespace
