#include "fesctl/design/design_spec_toml.hpp"

#include <optional>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "fesctl/config/docs_archive.hpp"
#include "fesctl/config/json_write_archive.hpp"
#include "fesctl/config/toml_read_archive.hpp"
#include "fesctl/config/toml_write_archive.hpp"

namespace fesctl::design {

namespace {

// A plant polynomial is written by hand; beyond 50 coefficients a root finder and the
// Diophantine solver would only run long on a mistake.
constexpr std::size_t kMaxCoefficients = 50;

// The layout of a design file: [plant] with the model and the disturbance, [controller]
// with the DesignSpec, the optional [repetitive] plug-in.
struct DesignFile {
  std::string description;
  std::vector<double> num;
  std::vector<double> den;
  int nk = 0;
  double Ts_s = 0.0;
  std::vector<WeightingFactor> disturbance;  ///< empty: none given (D = 1)
  DesignSpec controller;
  std::optional<RepetitiveSpec> repetitive;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(FESCTL_NVP(description).doc("free text"));
    a->Table("plant", "q^-nk B / A", [&](auto& t) {
      t.Visit(FESCTL_NVP(num)
                  .at_least(-1e6)
                  .at_most(1e6)
                  .required()
                  .at_most_items(kMaxCoefficients)
                  .doc("B, lowest power of q^-1 first"));
      t.Visit(FESCTL_NVP(den)
                  .at_least(-1e6)
                  .at_most(1e6)
                  .required()
                  .at_most_items(kMaxCoefficients)
                  .doc("A, lowest power of q^-1 first (normalised to a_0 = 1)"));
      t.Visit(FESCTL_NVP(nk).required().at_least(0).at_most(1000).in_unit("samples").doc("dead time"));
      t.Visit(FESCTL_NVP(Ts_s).required().above(0).at_most(3600).in_unit("s").doc("sample time"));
      t.Visit(FESCTL_NVP(disturbance).doc("disturbance denominator D of (2.4), to check (C2)"));
    });
    a->Visit(FESCTL_NVP(controller).required().doc("the design spec"));
    a->Visit(FESCTL_NVP(repetitive).doc("plug-in repetitive controller (2.57)-(2.66)"));
  }
};

DesignFile to_file(const DesignProblem& p) {
  DesignFile f;
  f.description = p.description;
  f.num = p.plant.B().coefficient_vector();
  f.den = p.plant.A().coefficient_vector();
  f.nk = p.plant.nk();
  f.Ts_s = p.plant.Ts_s();
  f.disturbance = p.spec.disturbance.value_or(std::vector<WeightingFactor>{});
  f.controller = p.spec;
  f.repetitive = p.spec.repetitive;
  return f;
}

}  // namespace

DesignProblem parse_design_problem(const std::string& text, const std::string& source) {
  const toml::table root = config::parse_toml_text(text, source);
  config::TomlReader r(root, "", source);
  DesignFile f;
  config::read_options(r, f);
  DesignProblem prob{model::TransferFunction(poly::Polynomial(f.num), poly::Polynomial(f.den), f.nk, f.Ts_s),
                     std::move(f.controller), std::move(f.description)};
  if (!f.disturbance.empty()) prob.spec.disturbance = std::move(f.disturbance);
  prob.spec.repetitive = f.repetitive;
  prob.spec.validate(f.Ts_s);
  return prob;
}

DesignProblem load_design_problem(const std::string& path) {
  return parse_design_problem(config::toml_file_text(path), path);
}

std::string format_design_problem(const DesignProblem& problem) { return config::write_toml(to_file(problem)); }

nlohmann::json design_problem_to_json(const DesignProblem& problem) {
  return config::options_to_json(to_file(problem));
}

std::string design_file_keys_markdown() { return config::markdown_table(config::option_rows<DesignFile>()); }

}  // namespace fesctl::design
