#include "fesctl/sessions/common/step_list_codec.hpp"

#include <stdexcept>

#include <nlohmann/json.hpp>

#include "fesctl/config/toml_reader.hpp"
#include "fesctl/config/toml_write_archive.hpp"

namespace fesctl::config {

void ValueCodec<std::vector<runtime::Step>>::read(TomlReader& reader, const std::string& key,
                                                 std::vector<runtime::Step>& out) {
  const auto pairs = reader.pairs(key);
  if (!pairs) return;
  std::vector<runtime::Step> steps;
  steps.reserve(pairs->size());
  for (const auto& [time, value] : *pairs) steps.push_back({time, value});
  try {
    (void)runtime::StepSchedule(0.0, steps);  // the schedule's own checks: increasing times
  } catch (const std::invalid_argument& e) {
    reader.fail(key, e.what());
  }
  out = std::move(steps);
}

std::string ValueCodec<std::vector<runtime::Step>>::toml_text(const std::vector<runtime::Step>& steps) {
  std::string t = "[";
  for (std::size_t i = 0; i < steps.size(); ++i) {
    t += (i == 0 ? "[" : ", [") + toml_float_text(steps[i].t_s) + ", " + toml_float_text(steps[i].value) + "]";
  }
  return t + "]";
}

nlohmann::json ValueCodec<std::vector<runtime::Step>>::to_json(const std::vector<runtime::Step>& steps) {
  nlohmann::json a = nlohmann::json::array();
  for (const runtime::Step& s : steps) a.push_back({s.t_s, s.value});
  return a;
}

}  // namespace fesctl::config
