#pragma once
// The steps of a piecewise-constant schedule (runtime::StepSchedule) as a value of a
// session file: "steps = [[15, 60], [35, 40]]", a list of [time_s, value] pairs with
// strictly increasing, non-negative times (checked on reading, naming the key).
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "fesctl/config/option.hpp"
#include "fesctl/runtime/step_schedule.hpp"

namespace fesctl::config {

class TomlReader;

template <>
struct ValueCodec<std::vector<runtime::Step>> {
  static void read(TomlReader& reader, const std::string& key, std::vector<runtime::Step>& out);
  static std::string toml_text(const std::vector<runtime::Step>& steps);
  static nlohmann::json to_json(const std::vector<runtime::Step>& steps);
  static const char* type_name() { return "array of [time_s, value] pairs"; }
};

}  // namespace fesctl::config
