// fesctl ilc analyze: convergence analysis of the variable-pass-length ILC law
// (Seel/Schauer/Raisch 2013, Theorem 1 (5), Bild 6) for a transfer-function model.
#include <fmt/format.h>

#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli_numbers.hpp"
#include "command_registry.hpp"
#include "fesctl/ilc/convergence_analysis.hpp"
#include "fesctl/model/transfer_function.hpp"
#include "fesctl/poly/polynomial.hpp"
#include "finite_output.hpp"
#include "json_document.hpp"

namespace {

struct AnalyzeArgs {
  std::string num;
  std::string den = "1";
  int nk = 0;
  double Ts_s = 0.02;
  std::optional<int> phase_lead;
  int pass_length = 40;
  double lambda_min = 0.0;
  double lambda_max = 2.0;
  double lambda_step = 0.05;
  std::optional<double> l1;
  std::optional<double> l2;
  bool json = false;
};

constexpr double kMaxPassLength = 400;
constexpr double kMaxLambdaGrid = 10'000;
constexpr fesctl::app::NumberBounds kGain{.min = -1e6, .max = 1e6};

void run_analyze(const AnalyzeArgs& a) {
  using namespace fesctl;
  if (a.l1.has_value() != a.l2.has_value())
    throw std::invalid_argument("--l1 and --l2 must be given together");
  auto parse = [](const char* option, const std::string& text) {
    try {
      return poly::Polynomial::parse(text);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string(option) + ": " + e.what());
    }
  };
  if (!(a.lambda_max >= a.lambda_min)) {
    throw std::invalid_argument(
        fmt::format("--lambda-max = {} is below --lambda-min = {}", a.lambda_max, a.lambda_min));
  }
  if ((a.lambda_max - a.lambda_min) / a.lambda_step > kMaxLambdaGrid) {
    throw std::invalid_argument(
        fmt::format("--lambda-step = {}: the grid [{}, {}] would have more than {} points", a.lambda_step,
                    a.lambda_min, a.lambda_max, kMaxLambdaGrid));
  }
  const model::TransferFunction G(parse("--num", a.num), parse("--den", a.den), a.nk, a.Ts_s);
  ilc::ConvergenceAnalysisOptions options;
  options.pass_length = a.pass_length;
  options.phase_lead = a.phase_lead;
  options.lambda_min = a.lambda_min;
  options.lambda_max = a.lambda_max;
  options.lambda_step = a.lambda_step;
  options.l1 = a.l1;
  options.l2 = a.l2;
  const ilc::ConvergenceAnalysis r = ilc::analyze_convergence(G, options);
  if (a.json) {
    fesctl::app::print_json(fesctl::app::json_document("ilc analyze", r.to_json()));
    return;
  }
  std::cout << fmt::format("pass length {}, phase lead {} (relative degree {})\n", r.pass_length,
                           r.phase_lead, r.relative_degree);
  std::cout << "lambda    gamma=||I-lambda P||_1    ||I-lambda P||_2\n";
  for (std::size_t i = 0; i < r.sweep.lambda.size(); ++i)
    std::cout << fmt::format("{:7.3f}   {:10.6f}{}             {:10.6f}\n", r.sweep.lambda[i],
                             r.sweep.gamma[i], r.sweep.gamma[i] <= 1.0 ? " " : "*", r.sweep.gamma_2norm[i]);
  std::cout << fmt::format(
      "monotone convergence (Theorem 1, gamma <= 1) for lambda in [0, {:.4f}]\n"
      "fastest: lambda = {:.4f}, gamma = {:.6f}\n",
      r.diagonal.monotone_lambda_max, r.diagonal.best_lambda, r.diagonal.best_gamma);
  if (r.gamma_inv)
    std::cout << fmt::format("L_inv({}, {}): gamma = {:.6f}, 2-norm {:.6f}\n", *r.l1, *r.l2, *r.gamma_inv,
                             *r.gamma_inv_2norm);
}

const fesctl::app::CommandRegistrar registrar{"ilc", [](CLI::App& root) {
  CLI::App* ilc = root.add_subcommand("ilc", "Iterative learning control with variable pass length");
  ilc->require_subcommand(1);
  auto args = std::make_shared<AnalyzeArgs>();
  CLI::App* analyze = ilc->add_subcommand(
      "analyze", "Convergence indicator gamma = ||I - P L||_1 of L_diag(lambda) and L_inv(l1, l2)");
  analyze->add_option("--num", args->num, "numerator B(q^-1), lowest power first, e.g. \"1.0494 -1.0174\"")
      ->required();
  analyze->add_option("--den", args->den, "denominator A(q^-1), lowest power first")->capture_default_str();
  using fesctl::app::add_number;
  // The lifted matrices are n_bar x n_bar and each lambda costs a product of two: n_bar is
  // capped where one analysis stays within seconds.
  add_number(analyze, "--nk", args->nk, "input delay in samples (q^-nk)", {.min = 0, .max = kMaxPassLength})
      ->capture_default_str();
  add_number(analyze, "--Ts-s,--Ts", args->Ts_s, "sample time in s", fesctl::app::kSampleTimeBounds_s)
      ->capture_default_str();
  add_number(analyze, "--phase-lead-samples,--phase-lead", args->phase_lead,
             "phase lead phi in samples (default: relative degree)", {.min = 0, .max = kMaxPassLength});
  add_number(analyze, "--pass-length-samples,--pass-length", args->pass_length,
             "maximum pass length n_bar in samples", {.min = 1, .max = kMaxPassLength})
      ->capture_default_str();
  add_number(analyze, "--lambda-min", args->lambda_min, "first lambda of the grid", kGain)
      ->capture_default_str();
  add_number(analyze, "--lambda-max", args->lambda_max, "last lambda of the grid", kGain)
      ->capture_default_str();
  add_number(analyze, "--lambda-step", args->lambda_step, "lambda grid step",
             {.min = 0, .max = 1e6, .min_open = true})
      ->capture_default_str();
  add_number(analyze, "--l1", args->l1, "L_inv diagonal l1", kGain);
  add_number(analyze, "--l2", args->l2, "L_inv subdiagonal l2", kGain);
  analyze->add_flag("--json", args->json, "print JSON");
  analyze->callback([args] { run_analyze(*args); });
}};

}  // namespace
