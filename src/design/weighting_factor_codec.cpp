#include "fesctl/design/weighting_factor_codec.hpp"

#include <cmath>

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "fesctl/base/checks.hpp"
#include "fesctl/config/toml_reader.hpp"
#include "fesctl/config/toml_write_archive.hpp"

namespace fesctl::config {
namespace {

using design::WeightingFactor;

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
      fail_value(source, n, full_key,
                 "unknown factor (use \"integrator\", \"nyquist\", \"none\", { sinusoid_rad_s = W }, "
                 "{ period_samples = N } or coefficients)");
    }
    return;
  }
  if (const auto* t = n.as_table()) {
    TomlReader f(*t, full_key, source);
    const bool sinusoid = f.has("sinusoid_rad_s");
    const bool period = f.has("period_samples");
    f.finish();
    if (sinusoid == period) {
      fail_value(source, n, full_key, "a factor table holds exactly one of sinusoid_rad_s, period_samples");
    }
    if (sinusoid) out.push_back(WeightingFactor::sinusoid(f.required_number("sinusoid_rad_s")));
    else out.push_back(WeightingFactor::period(f.required_integer<int>("period_samples")));
    return;
  }
  if (const auto* a = n.as_array()) {
    if (a->empty()) return;  // = 1
    if (all_numbers(*a)) {
      std::vector<double> c;
      for (std::size_t i = 0; i < a->size(); ++i) {
        const double x = *a->get(i)->value<double>();
        if (!std::isfinite(x)) fail_value(source, *a->get(i), fmt::format("{}[{}]", full_key, i), "must be finite");
        c.push_back(x);
      }
      out.push_back(WeightingFactor::given(std::move(c)));
      return;
    }
    if (!allow_list) fail_value(source, n, full_key, "nested factor lists are not allowed");
    for (std::size_t i = 0; i < a->size(); ++i)
      parse_factor(*a->get(i), source, fmt::format("{}[{}]", full_key, i), out, false);
    return;
  }
  fail_value(source, n, full_key, "must be a factor name, a factor table, coefficients, or a list of these");
}

std::string factor_text(const WeightingFactor& f) {
  switch (f.kind) {
    case WeightingFactor::Kind::integrator: return "\"integrator\"";
    case WeightingFactor::Kind::nyquist: return "\"nyquist\"";
    case WeightingFactor::Kind::sinusoid: return "{ sinusoid_rad_s = " + toml_float_text(f.omega_rad_s) + " }";
    case WeightingFactor::Kind::period: return "{ period_samples = " + std::to_string(f.period_samples) + " }";
    case WeightingFactor::Kind::coefficients: break;
  }
  std::string t = "[";
  for (std::size_t i = 0; i < f.coefficients.size(); ++i) t += (i == 0 ? "" : ", ") + toml_float_text(f.coefficients[i]);
  return t + "]";
}

nlohmann::json factor_json(const WeightingFactor& f) {
  switch (f.kind) {
    case WeightingFactor::Kind::integrator: return "integrator";
    case WeightingFactor::Kind::nyquist: return "nyquist";
    case WeightingFactor::Kind::sinusoid: return {{"sinusoid_rad_s", f.omega_rad_s}};
    case WeightingFactor::Kind::period: return {{"period_samples", f.period_samples}};
    case WeightingFactor::Kind::coefficients: break;
  }
  return f.coefficients;
}

}  // namespace

void ValueCodec<std::vector<WeightingFactor>>::read(TomlReader& reader, const std::string& key,
                                                    std::vector<WeightingFactor>& out) {
  out.clear();
  const toml::node* n = reader.value(key);
  FESCTL_CHECK(n != nullptr);  // the archive reads a codec only for a present key
  parse_factor(*n, reader.source(), reader.full_key(key), out, true);
}

std::string ValueCodec<std::vector<WeightingFactor>>::toml_text(const std::vector<WeightingFactor>& factors) {
  std::string t = "[";
  for (std::size_t i = 0; i < factors.size(); ++i) t += (i == 0 ? "" : ", ") + factor_text(factors[i]);
  return t + "]";
}

nlohmann::json ValueCodec<std::vector<WeightingFactor>>::to_json(const std::vector<WeightingFactor>& factors) {
  nlohmann::json a = nlohmann::json::array();
  for (const WeightingFactor& f : factors) a.push_back(factor_json(f));
  return a;
}

}  // namespace fesctl::config
