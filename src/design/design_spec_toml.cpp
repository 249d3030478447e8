#include "fesctl/design/design_spec_toml.hpp"

#include <fmt/format.h>

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "fesctl/config/toml_reader.hpp"

namespace fesctl::design {

namespace {

bool all_numbers(const toml::array& a) {
  for (const auto& e : a)
    if (!e.is_number()) return false;
  return true;
}

// One weighting factor, or (when allow_list) a list of them; full_key names it in errors.
void parse_factor(const toml::node& n, const std::string& source, const std::string& full_key,
                  std::vector<WeightingFactor>& out, bool allow_list) {
  if (const auto* s = n.as_string()) {
    const std::string name = s->get();
    if (name == "integrator") out.push_back(WeightingFactor::integrator());
    else if (name == "nyquist") out.push_back(WeightingFactor::nyquist());
    else if (name == "none") {
    } else {
      config::fail_value(source, n, full_key,
                         "unknown factor (use \"integrator\", \"nyquist\", \"none\", { sinusoid_rad_s = W }, "
                         "{ period_samples = N } or coefficients)");
    }
    return;
  }
  if (const auto* t = n.as_table()) {
    config::TomlReader f(*t, full_key, source);
    const bool sinusoid = f.has("sinusoid_rad_s");
    const bool period = f.has("period_samples");
    f.finish();
    if (sinusoid == period) {
      config::fail_value(source, n, full_key, "a factor table holds exactly one of sinusoid_rad_s, period_samples");
    }
    if (sinusoid) out.push_back(WeightingFactor::sinusoid(f.required_number("sinusoid_rad_s")));
    else out.push_back(WeightingFactor::period(f.required_integer<int>("period_samples")));
    return;
  }
  if (const auto* a = n.as_array()) {
    if (a->empty()) return;  // = 1
    if (all_numbers(*a)) {
      std::vector<double> c;
      for (std::size_t i = 0; i < a->size(); ++i) c.push_back(*a->get(i)->value<double>());
      out.push_back(WeightingFactor::given(std::move(c)));
      return;
    }
    if (!allow_list) config::fail_value(source, n, full_key, "nested factor lists are not allowed");
    for (std::size_t i = 0; i < a->size(); ++i)
      parse_factor(*a->get(i), source, fmt::format("{}[{}]", full_key, i), out, false);
    return;
  }
  config::fail_value(source, n, full_key, "must be a factor name, a factor table, coefficients, or a list of these");
}

std::vector<WeightingFactor> factors(config::TomlReader& r, const std::string& key, std::vector<WeightingFactor> fallback) {
  const toml::node* n = r.value(key);
  if (n == nullptr) return fallback;
  std::vector<WeightingFactor> out;
  parse_factor(*n, r.source(), r.full_key(key), out, true);
  return out;
}

template <typename Enum>
Enum choice(config::TomlReader& r, const std::string& key, Enum fallback,
            std::initializer_list<std::pair<const char*, Enum>> options) {
  if (!r.has(key)) return fallback;
  const std::string v = r.string(key, "");
  std::string list;
  for (const auto& [name, e] : options) {
    if (v == name) return e;
    list += (list.empty() ? "\"" : ", \"") + std::string(name) + "\"";
  }
  r.fail(key, "must be one of " + list);
}

}  // namespace

DesignProblem parse_design_problem(const std::string& text, const std::string& source) {
  const toml::table root = config::parse_toml_text(text, source);
  config::TomlReader r(root, "", source);

  config::TomlReader p = r.required_table("plant");
  std::vector<double> num = p.required_numbers("num");
  std::vector<double> den = p.required_numbers("den");
  const int nk = p.required_integer<int>("nk");
  const double Ts = p.required_number("Ts_s");
  DesignProblem prob{model::TransferFunction(poly::Polynomial(std::move(num)), poly::Polynomial(std::move(den)), nk, Ts),
                     DesignSpec{}, ""};
  DesignSpec& s = prob.spec;
  prob.description = r.string("description", prob.description);
  if (p.has("disturbance")) s.disturbance = factors(p, "disturbance", {});
  p.finish();

  config::TomlReader c = r.required_table("controller");
  if (!c.has("method")) {
    throw std::invalid_argument(fmt::format("{}: controller.method is missing (\"lqg\" or \"pole_placement\" is required)", source));
  }
  s.method = choice<Method>(c, "method", s.method, {{"lqg", Method::lqg}, {"pole_placement", Method::pole_placement}});
  s.rho = c.number("rho", s.rho);
  s.observer_rise_time_s = c.number("observer_rise_time_s", s.observer_rise_time_s);
  s.reference_rise_time_s = c.number("reference_rise_time_s", s.reference_rise_time_s);
  s.closed_loop_rise_time_s = c.number("closed_loop_rise_time_s", s.closed_loop_rise_time_s);
  s.u_min = c.number("u_min", s.u_min);
  s.u_max = c.number("u_max", s.u_max);
  s.gain_scale = c.number("gain_scale", s.gain_scale);
  s.cancel_max_radius = c.number("cancel_max_radius", s.cancel_max_radius);
  s.cancel_min_damping = c.number("cancel_min_damping", s.cancel_min_damping);
  s.observer_order = c.integer("observer_order", s.observer_order);
  s.reference_order = c.integer("reference_order", s.reference_order);
  s.closed_loop_order = c.integer("closed_loop_order", s.closed_loop_order);
  s.Rd = factors(c, "Rd", s.Rd);
  s.Sd = factors(c, "Sd", s.Sd);
  s.separation = choice<Separation>(c, "separation", s.separation,
                                    {{"complete", Separation::complete}, {"incomplete", Separation::incomplete}});
  s.cancel = choice<Cancellation>(c, "cancel", s.cancel,
                                  {{"none", Cancellation::none},
                                   {"poles", Cancellation::poles},
                                   {"zeros", Cancellation::zeros},
                                   {"well_damped", Cancellation::well_damped}});
  s.anti_windup = choice<AntiWindup>(c, "anti_windup", s.anti_windup,
                                     {{"observer", AntiWindup::observer}, {"deadbeat", AntiWindup::deadbeat}});
  c.finish();

  if (r.has("repetitive")) {
    config::TomlReader t = r.table("repetitive");
    RepetitiveSpec rs;
    rs.period_samples = t.required_integer<int>("period_samples");
    rs.gain = t.number("gain", rs.gain);
    rs.q_filter = choice<QFilter>(t, "q_filter", rs.q_filter, {{"unity", QFilter::unity}, {"fir3", QFilter::fir3}});
    rs.cancel_max_radius = t.number("cancel_max_radius", rs.cancel_max_radius);
    rs.cancel_min_damping = t.number("cancel_min_damping", rs.cancel_min_damping);
    t.finish();
    s.repetitive = rs;
  }
  r.finish();
  s.validate(Ts);
  return prob;
}

DesignProblem load_design_problem(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("cannot open design spec '" + path + "'");
  std::ostringstream os;
  os << in.rdbuf();
  return parse_design_problem(os.str(), path);
}

}  // namespace fesctl::design
