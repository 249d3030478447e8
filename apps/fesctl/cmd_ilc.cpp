// fesctl ilc analyze: convergence analysis of the variable-pass-length ILC law
// (Seel/Schauer/Raisch 2013, Theorem 1 (5), Bild 6) for a transfer-function model, and
// with a reference and a toe-contact curve the full-pass condition of §2.2 / footnote 3.
#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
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
  std::string reference_path, toe_contact_path, record_path, summary_path;
  double condition_lambda = 0.6;
  std::string q_filter = "butterworth";
  int q_order = 2;
  double q_cutoff_hz = 5.0;
  std::string q_edge = "row_normalised";
  bool json = false;
};

// One line of numbers separated by blanks or commas; '#' starts a comment.
std::vector<double> numbers_of_line(const std::string& line, const std::string& where) {
  std::string text = line.substr(0, line.find('#'));
  for (char& ch : text)
    if (ch == ',' || ch == ';' || ch == '\t') ch = ' ';
  std::istringstream in(text);
  std::vector<double> out;
  std::string word;
  while (in >> word) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(word, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != word.size() || !std::isfinite(v))
      throw std::invalid_argument(fmt::format("{}: '{}' is not a finite number", where, word));
    out.push_back(v);
  }
  return out;
}

// The non-empty lines of a numbers file, each a vector.
std::vector<std::vector<double>> number_lines(const char* option, const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(fmt::format("{} {}: cannot open the file", option, path));
  std::vector<std::vector<double>> lines;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    std::vector<double> v = numbers_of_line(line, fmt::format("{} {}:{}", option, path, number));
    if (!v.empty()) lines.push_back(std::move(v));
  }
  return lines;
}

// A whole curve: every number of the file, in order, whatever the line breaks.
std::vector<double> curve_of(const char* option, const std::string& path) {
  std::vector<double> all;
  for (const std::vector<double>& line : number_lines(option, path))
    all.insert(all.end(), line.begin(), line.end());
  if (all.empty()) throw std::invalid_argument(fmt::format("{} {}: the file holds no numbers", option, path));
  return all;
}

// reference, toe_contact_curve and strides[].angle_measured of a drop-foot summary.json.
void read_session_summary(const std::string& path, fesctl::ilc::ConvergenceAnalysisOptions& o) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(fmt::format("--summary {}: cannot open the file", path));
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
    o.reference = j.at("reference").get<std::vector<double>>();
    o.toe_contact = j.at("toe_contact_curve").get<std::vector<double>>();
    o.passes.clear();
    for (const nlohmann::json& s : j.at("strides"))
      o.passes.push_back(s.at("angle_measured").get<std::vector<double>>());
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(
        fmt::format("--summary {}: not a drop-foot session summary (reference, toe_contact_curve, "
                    "strides[].angle_measured): {}",
                    path, e.what()));
  }
}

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
  if (!a.summary_path.empty()) {
    if (!a.reference_path.empty() || !a.toe_contact_path.empty() || !a.record_path.empty())
      throw std::invalid_argument(
          "--summary gives the reference, toe-contact curve and record: drop --reference, "
          "--toe-contact and --record");
    read_session_summary(a.summary_path, options);
  } else if (a.reference_path.empty() != a.toe_contact_path.empty()) {
    throw std::invalid_argument("--reference and --toe-contact must be given together");
  } else if (!a.reference_path.empty()) {
    options.reference = curve_of("--reference", a.reference_path);
    options.toe_contact = curve_of("--toe-contact", a.toe_contact_path);
    if (!a.record_path.empty()) options.passes = number_lines("--record", a.record_path);
  } else if (!a.record_path.empty()) {
    throw std::invalid_argument("--record needs --reference and --toe-contact");
  }
  options.condition_lambda = a.condition_lambda;
  if (a.q_filter == "butterworth") {
    ilc::QFilterOptions q;
    q.order = a.q_order;
    q.cutoff_hz = a.q_cutoff_hz;
    q.sample_rate_hz = 1.0 / a.Ts_s;
    q.edge = a.q_edge == "truncated" ? ilc::QEdge::truncated : ilc::QEdge::row_normalised;
    try {
      q.validate();
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(
          fmt::format("--q-cutoff-hz = {} / --q-order = {}: {}", a.q_cutoff_hz, a.q_order, e.what()));
    }
    options.q_filter = q;
  }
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
  if (r.full_pass) {
    const ilc::FullPassCondition& f = *r.full_pass;
    std::cout << fmt::format(
        "full-pass condition (footnote 3), L_diag({}), Q {}:\n"
        "  Delta = min_k r(k) - c(k+1) = {:.6f} (k = {})\n"
        "  delta_y bound (largest fall of y = P Q w, w in [0, 1]) = {:.6f} (plant alone {:.6f}; largest rise "
        "{:.6f})\n"
        "  gamma = {:.6f}\n"
        "  by the bound: delta_y < Delta and gamma < 1 {}; per sample min_k r(k) - c(k+1) - delta_k = {:.6f} "
        "(k = {}): {}\n",
        *r.condition_lambda, a.q_filter, f.margin.delta, f.margin.sample, f.bound.fall,
        f.bound_plant_only.fall, f.bound.rise, f.gamma,
        f.holds_uniformly_by_bound() ? "holds" : "does not hold", f.margin_after_fall,
        f.margin_after_fall_sample, f.holds_by_bound() ? "holds" : "does not hold");
    if (f.record)
      std::cout << fmt::format("  by the record: largest fall {:.6f} (rise {:.6f}): {}\n", f.record->fall,
                               f.record->rise, *f.holds_by_record() ? "holds" : "does not hold");
  }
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
  analyze->add_option(
      "--reference", args->reference_path,
      "full-pass condition: file of r(1..n_bar) (numbers separated by blanks, commas or lines)");
  analyze->add_option("--toe-contact", args->toe_contact_path, "full-pass condition: file of c(1..n_bar)");
  analyze->add_option(
      "--record", args->record_path,
      "full-pass condition: measured passes, one y_j(1..n_j) per line (delta_y from the record)");
  analyze->add_option(
      "--summary", args->summary_path,
      "full-pass condition: reference, toe-contact curve and passes from a drop-foot summary.json");
  add_number(analyze, "--condition-lambda", args->condition_lambda, "full-pass condition: L_diag gain", kGain)
      ->capture_default_str();
  analyze->add_option("--q-filter", args->q_filter, "full-pass condition: Q filter")
      ->check(CLI::IsMember({"butterworth", "identity"}))
      ->capture_default_str();
  add_number(analyze, "--q-order", args->q_order, "Butterworth order of Q", {.min = 1, .max = 12})
      ->capture_default_str();
  add_number(analyze, "--q-cutoff-hz", args->q_cutoff_hz, "cut-off of Q in Hz",
             {.min = 0, .max = 1e6, .min_open = true})
      ->capture_default_str();
  analyze->add_option("--q-edge", args->q_edge, "rows of Q: unit DC gain (row_normalised) or plain Toeplitz")
      ->check(CLI::IsMember({"row_normalised", "truncated"}))
      ->capture_default_str();
  analyze->add_flag("--json", args->json, "print JSON");
  analyze->callback([args] { run_analyze(*args); });
}};

}  // namespace
