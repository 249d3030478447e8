// fesctl session drop-foot-ilc FILE --out DIR: the drop-foot ILC session of
// Seel/Schauer/Raisch 2013 §3-§5 on the virtual foot.
#include <fmt/format.h>

#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "command_registry.hpp"
#include "session_command.hpp"
#include "fesctl/sessions/drop_foot_config.hpp"
#include "fesctl/sessions/drop_foot_session.hpp"

namespace {

struct DropFootArgs {
  std::string config_path;
  std::string out_dir;
  std::optional<double> lambda;
  std::optional<int> strides;
  std::optional<double> first_level;
  std::optional<double> high_angle_weight;
  std::optional<std::uint64_t> seed;
  bool json = false;
};

void run(const DropFootArgs& a) {
  using namespace fesctl::sessions;
  DropFootConfig config = load_drop_foot_config(a.config_path);
  if (a.lambda) {
    config.learning.learning_matrix = "diagonal";
    config.learning.lambda = *a.lambda;
  }
  if (a.strides) config.strides = *a.strides;
  if (a.first_level) config.first_profile.level = *a.first_level;
  if (a.high_angle_weight) config.learning.high_angle_weight = *a.high_angle_weight;
  if (a.seed) {
    config.seed = *a.seed;
    config.foot.seed = static_cast<unsigned>(*a.seed);
  }
  try {
    config.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("after command-line overrides: ") + e.what());
  }
  const DropFootResult result = run_drop_foot_session(config);
  const std::vector<std::string> figures = write_drop_foot_outputs(result, config, a.out_dir);
  if (a.json) {
    nlohmann::json out;
    out["full_pass_length"] = result.full_pass_length;
    out["first_full_stride"] = result.first_full_stride();
    out["gamma"] = result.design.gamma;
    nlohmann::json strides = nlohmann::json::array();
    for (const DropFootStride& s : result.strides)
      strides.push_back({{"stride", s.stride}, {"pass_length", s.pass_length},
                         {"error_l1_measured", s.error_l1_measured},
                         {"error_l1_mpl", s.error_l1_mpl}});
    out["strides"] = strides;
    out["figures"] = figures;
    std::cout << out.dump(2) << '\n';
    return;
  }
  const DropFootIdentified& m = result.model;
  std::cout << fmt::format("identified G = q^-{} ({}) / ({}), fit {:.1f} % on {} samples\n", m.nk,
                           fmt::join(m.num, " "), fmt::join(m.den, " "), m.fit_percent, m.samples);
  const DropFootDesign& d = result.design;
  std::cout << fmt::format(
      "design: {} L (lambda {}, l1 {}, l2 {}), phase lead {}, gamma = {:.4f} "
      "(L_diag: best lambda {:.3f}, gamma {:.3f}, monotone up to {:.3f})\n",
      d.learning_matrix, d.lambda, d.l1, d.l2, d.phase_lead, d.gamma, d.best_lambda,
      d.best_gamma, d.monotone_lambda_max);
  std::cout << "stride  n_j  ||H e||_1  ||e||_1 (MPL)\n";
  for (const DropFootStride& s : result.strides)
    std::cout << fmt::format("{:6d}  {:3d}  {:9.3f}  {:9.3f}\n", s.stride, s.pass_length,
                             s.error_l1_measured, s.error_l1_mpl);
  std::cout << fmt::format("full pass length {} first reached in stride {}\n",
                           result.full_pass_length, result.first_full_stride());
  std::cout << "wrote " << a.out_dir << "/summary.json";
  for (const std::string& f : figures) std::cout << ", " << f;
  std::cout << '\n';
}

const fesctl::app::CommandRegistrar registrar{"session-drop-foot-ilc", [](CLI::App& root) {
  CLI::App& session = fesctl::app::session_command(root);
  auto args = std::make_shared<DropFootArgs>();
  CLI::App* cmd = session.add_subcommand(
      "drop-foot-ilc", "Drop-foot ILC with variable pass length on the virtual foot");
  cmd->add_option("config", args->config_path, "session file (TOML), e.g. examples/drop_foot.toml")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", args->out_dir, "output directory (summary.json, strides.csv, figures)")
      ->required();
  cmd->add_option("--lambda", args->lambda, "diagonal learning gain (overrides the file)");
  cmd->add_option("--strides", args->strides, "number of learning strides (overrides the file)");
  cmd->add_option("--first-level", args->first_level,
                  "level of the trapezoid first profile (overrides the file)");
  cmd->add_option("--high-angle-weight", args->high_angle_weight,
                  "asymmetric law: weight of too-high angles in [0, 1] (overrides the file)");
  cmd->add_option("--seed", args->seed, "random seed (overrides the file)");
  cmd->add_flag("--json", args->json, "print the per-stride results as JSON");
  cmd->callback([args] { run(*args); });
}};

}  // namespace
