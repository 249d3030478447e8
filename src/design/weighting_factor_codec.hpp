#pragma once
// The file form of a list of weighting factors (R̄_d, S̄_d, the disturbance D) for the
// option archives of config/option.hpp: a factor is "integrator", "nyquist",
// { sinusoid_rad_s = W }, { period_samples = N }, a coefficient array [1, -1.9, 1] or
// "none"; a key holds one factor or a list of them (an empty list is 1).
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "fesctl/config/option.hpp"
#include "fesctl/design/weighting_factors.hpp"

namespace fesctl::config {
class TomlReader;

template <>
struct ValueCodec<std::vector<design::WeightingFactor>> {
  static void read(TomlReader& reader, const std::string& key, std::vector<design::WeightingFactor>& out);
  static std::string toml_text(const std::vector<design::WeightingFactor>& factors);
  static nlohmann::json to_json(const std::vector<design::WeightingFactor>& factors);
  static const char* type_name() { return "factor or list of factors"; }
};

}  // namespace fesctl::config
