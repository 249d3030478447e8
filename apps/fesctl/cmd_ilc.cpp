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
#include "fesctl/ilc/convergence.hpp"
#include "fesctl/ilc/learning_matrices.hpp"
#include "fesctl/ilc/lifted_model.hpp"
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
  const int phi = a.phase_lead.value_or(ilc::relative_degree(G));
  const Eigen::MatrixXd P = ilc::lifted_matrix(G, a.pass_length, phi);
  // A phase lead past the plant's response leaves nothing to learn from: P = 0 and every
  // lambda gives gamma = 1, which would rank lambda = 0 as "fastest".
  if (P.isZero(0.0)) {
    throw std::invalid_argument(
        fmt::format("--phase-lead-samples = {}: the lifted plant over --pass-length-samples = {} is zero "
                    "(the lead is past "
                    "the plant's response; the relative degree is {}), so no learning gain can be judged",
                    phi, a.pass_length, ilc::relative_degree(G)));
  }
  const ilc::LambdaSweep sweep =
      ilc::sweep_diagonal_gain(P, ilc::lambda_grid(a.lambda_min, a.lambda_max, a.lambda_step));
  const ilc::DiagonalGainDesign design = ilc::design_diagonal_gain(P);
  std::optional<double> gamma_inv, gamma_inv_2norm;
  if (a.l1) {
    const Eigen::MatrixXd L = ilc::inversion_learning_matrix(a.pass_length, *a.l1, *a.l2);
    gamma_inv = ilc::convergence_gamma(P, L);
    gamma_inv_2norm = ilc::convergence_gamma_2norm(P, L);
  }
  if (a.json) {
    nlohmann::json out = fesctl::app::json_document("ilc analyze");
    out["pass_length"] = a.pass_length;
    out["phase_lead"] = phi;
    out["relative_degree"] = ilc::relative_degree(G);
    out["lambda"] = sweep.lambda;
    out["gamma"] = sweep.gamma;
    out["gamma_2norm"] = sweep.gamma_2norm;
    out["monotone_lambda_max"] = design.monotone_lambda_max;
    out["best_lambda"] = design.best_lambda;
    out["best_gamma"] = design.best_gamma;
    if (gamma_inv) {
      out["l1"] = *a.l1;
      out["l2"] = *a.l2;
      out["gamma_inv"] = *gamma_inv;
      out["gamma_inv_2norm"] = *gamma_inv_2norm;
    }
    fesctl::app::print_json(out);
    return;
  }
  std::cout << fmt::format("pass length {}, phase lead {} (relative degree {})\n", a.pass_length,
                           phi, ilc::relative_degree(G));
  std::cout << "lambda    gamma=||I-lambda P||_1    ||I-lambda P||_2\n";
  for (std::size_t i = 0; i < sweep.lambda.size(); ++i)
    std::cout << fmt::format("{:7.3f}   {:10.6f}{}             {:10.6f}\n", sweep.lambda[i],
                             sweep.gamma[i], sweep.gamma[i] <= 1.0 ? " " : "*",
                             sweep.gamma_2norm[i]);
  std::cout << fmt::format(
      "monotone convergence (Theorem 1, gamma <= 1) for lambda in [0, {:.4f}]\n"
      "fastest: lambda = {:.4f}, gamma = {:.6f}\n",
      design.monotone_lambda_max, design.best_lambda, design.best_gamma);
  if (gamma_inv)
    std::cout << fmt::format("L_inv({}, {}): gamma = {:.6f}, 2-norm {:.6f}\n", *a.l1, *a.l2,
                             *gamma_inv, *gamma_inv_2norm);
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
