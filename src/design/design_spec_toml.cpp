#include "design/design_spec_toml.hpp"

#include <toml++/toml.h>

#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace fesctl::design {

namespace {

[[noreturn]] void fail(const std::string& source, const std::string& key, const std::string& why) {
  throw std::invalid_argument(source + ": " + key + ": " + why);
}

void reject_unknown(const toml::table& t, const std::set<std::string>& allowed, const std::string& source,
                    const std::string& prefix) {
  for (const auto& [k, v] : t) {
    (void)v;
    const std::string key(k.str());
    if (!allowed.count(key)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(source, prefix + key, "unknown key (allowed: " + list + ")");
    }
  }
}

double number(const toml::node& n, const std::string& source, const std::string& key) {
  if (auto v = n.value<double>()) return *v;  // integers convert too
  fail(source, key, "must be a number");
}

int integer(const toml::node& n, const std::string& source, const std::string& key) {
  if (auto v = n.as_integer()) return static_cast<int>(v->get());
  fail(source, key, "must be an integer");
}

std::string string(const toml::node& n, const std::string& source, const std::string& key) {
  if (auto v = n.as_string()) return v->get();
  fail(source, key, "must be a string");
}

std::vector<double> numbers(const toml::node& n, const std::string& source, const std::string& key) {
  const toml::array* a = n.as_array();
  if (!a || a->empty()) fail(source, key, "must be a non-empty array of numbers");
  std::vector<double> out;
  for (std::size_t i = 0; i < a->size(); ++i) out.push_back(number(*a->get(i), source, key + "[" + std::to_string(i) + "]"));
  return out;
}

bool all_numbers(const toml::array& a) {
  for (const auto& e : a)
    if (!e.is_number()) return false;
  return true;
}

void parse_factor(const toml::node& n, const std::string& source, const std::string& key,
                  std::vector<WeightingFactor>& out, bool allow_list) {
  if (const auto* s = n.as_string()) {
    const std::string name = s->get();
    if (name == "integrator") out.push_back(WeightingFactor::integrator());
    else if (name == "nyquist") out.push_back(WeightingFactor::nyquist());
    else if (name == "none") {
    } else {
      fail(source, key, "unknown factor \"" + name +
                            "\" (use \"integrator\", \"nyquist\", \"none\", { sinusoid_rad_s = W }, "
                            "{ period_samples = N } or coefficients)");
    }
    return;
  }
  if (const auto* t = n.as_table()) {
    reject_unknown(*t, {"sinusoid_rad_s", "period_samples"}, source, key + ".");
    if (t->size() != 1) fail(source, key, "a factor table holds exactly one of sinusoid_rad_s, period_samples");
    if (const auto* w = t->get("sinusoid_rad_s")) {
      out.push_back(WeightingFactor::sinusoid(number(*w, source, key + ".sinusoid_rad_s")));
    } else {
      out.push_back(WeightingFactor::period(integer(*t->get("period_samples"), source, key + ".period_samples")));
    }
    return;
  }
  if (const auto* a = n.as_array()) {
    if (a->empty()) return;  // = 1
    if (all_numbers(*a)) {
      out.push_back(WeightingFactor::given(numbers(n, source, key)));
      return;
    }
    if (!allow_list) fail(source, key, "nested factor lists are not allowed");
    for (std::size_t i = 0; i < a->size(); ++i)
      parse_factor(*a->get(i), source, key + "[" + std::to_string(i) + "]", out, false);
    return;
  }
  fail(source, key, "must be a factor name, a factor table, coefficients, or a list of these");
}

std::vector<WeightingFactor> factors(const toml::node& n, const std::string& source, const std::string& key) {
  std::vector<WeightingFactor> out;
  parse_factor(n, source, key, out, true);
  return out;
}

template <typename Enum>
Enum choice(const toml::node& n, const std::string& source, const std::string& key,
            std::initializer_list<std::pair<const char*, Enum>> options) {
  const std::string v = string(n, source, key);
  std::string list;
  for (const auto& [name, e] : options) {
    if (v == name) return e;
    list += (list.empty() ? "\"" : ", \"") + std::string(name) + "\"";
  }
  fail(source, key, "\"" + v + "\" is not one of " + list);
}

const toml::table& required_table(const toml::table& root, const char* name, const std::string& source) {
  const toml::node* n = root.get(name);
  if (!n) fail(source, name, "missing table [" + std::string(name) + "]");
  if (!n->is_table()) fail(source, name, "must be a table");
  return *n->as_table();
}

}  // namespace

DesignProblem parse_design_problem(const std::string& text, const std::string& source) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << source << ":" << e.source().begin.line << ":" << e.source().begin.column << ": " << e.description();
    throw std::invalid_argument(os.str());
  }
  reject_unknown(root, {"description", "plant", "controller", "repetitive"}, source, "");

  const toml::table& p = required_table(root, "plant", source);
  reject_unknown(p, {"num", "den", "nk", "Ts_s", "disturbance"}, source, "plant.");
  for (const char* k : {"num", "den", "nk", "Ts_s"})
    if (!p.get(k)) fail(source, std::string("plant.") + k, "missing");
  const double Ts = number(*p.get("Ts_s"), source, "plant.Ts_s");
  DesignProblem prob{model::TransferFunction(poly::Polynomial(numbers(*p.get("num"), source, "plant.num")),
                                             poly::Polynomial(numbers(*p.get("den"), source, "plant.den")),
                                             integer(*p.get("nk"), source, "plant.nk"), Ts),
                     DesignSpec{}, ""};
  DesignSpec& s = prob.spec;
  if (const auto* d = root.get("description")) prob.description = string(*d, source, "description");
  if (const auto* d = p.get("disturbance")) s.disturbance = factors(*d, source, "plant.disturbance");

  const toml::table& c = required_table(root, "controller", source);
  reject_unknown(c,
                 {"method", "rho", "Rd", "Sd", "observer_rise_time_s", "reference_rise_time_s",
                  "closed_loop_rise_time_s", "separation", "cancel", "u_min", "u_max", "gain_scale",
                  "observer_order", "reference_order", "closed_loop_order", "anti_windup", "cancel_max_radius",
                  "cancel_min_damping"},
                 source, "controller.");
  if (!c.get("method")) fail(source, "controller.method", "missing (\"lqg\" or \"pole_placement\")");
  s.method = choice<Method>(*c.get("method"), source, "controller.method",
                            {{"lqg", Method::lqg}, {"pole_placement", Method::pole_placement}});
  auto num_opt = [&](const char* k, double& dst) {
    if (const auto* n = c.get(k)) dst = number(*n, source, std::string("controller.") + k);
  };
  auto int_opt = [&](const char* k, int& dst) {
    if (const auto* n = c.get(k)) dst = integer(*n, source, std::string("controller.") + k);
  };
  num_opt("rho", s.rho);
  num_opt("observer_rise_time_s", s.observer_rise_time_s);
  num_opt("reference_rise_time_s", s.reference_rise_time_s);
  num_opt("closed_loop_rise_time_s", s.closed_loop_rise_time_s);
  num_opt("u_min", s.u_min);
  num_opt("u_max", s.u_max);
  num_opt("gain_scale", s.gain_scale);
  num_opt("cancel_max_radius", s.cancel_max_radius);
  num_opt("cancel_min_damping", s.cancel_min_damping);
  int_opt("observer_order", s.observer_order);
  int_opt("reference_order", s.reference_order);
  int_opt("closed_loop_order", s.closed_loop_order);
  if (const auto* n = c.get("Rd")) s.Rd = factors(*n, source, "controller.Rd");
  if (const auto* n = c.get("Sd")) s.Sd = factors(*n, source, "controller.Sd");
  if (const auto* n = c.get("separation"))
    s.separation = choice<Separation>(*n, source, "controller.separation",
                                      {{"complete", Separation::complete}, {"incomplete", Separation::incomplete}});
  if (const auto* n = c.get("cancel"))
    s.cancel = choice<Cancellation>(*n, source, "controller.cancel",
                                    {{"none", Cancellation::none},
                                     {"poles", Cancellation::poles},
                                     {"zeros", Cancellation::zeros},
                                     {"well_damped", Cancellation::well_damped}});
  if (const auto* n = c.get("anti_windup"))
    s.anti_windup = choice<AntiWindup>(*n, source, "controller.anti_windup",
                                       {{"observer", AntiWindup::observer}, {"deadbeat", AntiWindup::deadbeat}});

  if (const auto* rn = root.get("repetitive")) {
    if (!rn->is_table()) fail(source, "repetitive", "must be a table");
    const toml::table& r = *rn->as_table();
    reject_unknown(r, {"period_samples", "gain", "q_filter", "cancel_max_radius", "cancel_min_damping"}, source,
                   "repetitive.");
    RepetitiveSpec rs;
    if (!r.get("period_samples")) fail(source, "repetitive.period_samples", "missing");
    rs.period_samples = integer(*r.get("period_samples"), source, "repetitive.period_samples");
    if (const auto* n = r.get("gain")) rs.gain = number(*n, source, "repetitive.gain");
    if (const auto* n = r.get("q_filter"))
      rs.q_filter = choice<QFilter>(*n, source, "repetitive.q_filter", {{"unity", QFilter::unity}, {"fir3", QFilter::fir3}});
    if (const auto* n = r.get("cancel_max_radius")) rs.cancel_max_radius = number(*n, source, "repetitive.cancel_max_radius");
    if (const auto* n = r.get("cancel_min_damping")) rs.cancel_min_damping = number(*n, source, "repetitive.cancel_min_damping");
    s.repetitive = rs;
  }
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
