// fesctl options --json: every subcommand and its options as the command line declares
// them (names, required, flag or value, and for add_number()/add_path() options their
// bounds and kind). Not in --help: it is for scripts/hostile-rows.py, which writes the
// hostile rows of every numeric and path option from it, and for the CTest that fails
// when apps/fesctl/tests/hostile_cases.txt no longer matches the declarations.
#include <cmath>
#include <iostream>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_numbers.hpp"
#include "command_registry.hpp"

namespace {

nlohmann::json bound(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

nlohmann::json option_json(const CLI::Option& o) {
  nlohmann::json j;
  // "--samples" (the first long name, the one messages use), "-x", or a positional's name
  const auto& lnames = o.get_lnames();
  const auto& snames = o.get_snames();
  j["name"] = !lnames.empty()   ? "--" + lnames.front()
              : !snames.empty() ? "-" + snames.front()
                                : o.get_name(true);
  j["names"] = lnames;
  j["positional"] = o.get_positional();
  j["required"] = o.get_required();
  j["flag"] = o.get_expected_max() == 0;
  const auto& declared = fesctl::app::declared_values();
  if (const auto it = declared.find(&o); it != declared.end()) {
    const fesctl::app::DeclaredValue& d = it->second;
    if (d.number) {
      j["number"] = {{"min", bound(d.bounds.min)},
                     {"max", bound(d.bounds.max)},
                     {"min_open", d.bounds.min_open},
                     {"max_open", d.bounds.max_open},
                     {"integer", d.integer}};
    }
    j["path"] = d.path;
  }
  return j;
}

void collect(const CLI::App& app, const std::string& path, nlohmann::json& out) {
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    const std::string sub_path = path.empty() ? sub->get_name() : path + " " + sub->get_name();
    nlohmann::json options = nlohmann::json::array();
    for (const CLI::Option* o : sub->get_options()) {
      if (o->check_lname("help")) continue;
      options.push_back(option_json(*o));
    }
    out.push_back({{"path", sub_path},
                   {"leaf", sub->get_subcommands([](const CLI::App*) { return true; }).empty()},
                   {"options", options}});
    collect(*sub, sub_path, out);
  }
}

fesctl::app::CommandRegistrar reg{
    "options", [](CLI::App& root) {
      auto* cmd = root.add_subcommand("options", "Every subcommand's declared options as JSON (for scripts)");
      cmd->group("");  // not listed in --help
      auto json = std::make_shared<bool>(false);
      cmd->add_flag("--json", *json, "print JSON (the only form)");
      // the callback owns the flag's storage: the flag writes *json while parsing, after this returns
      cmd->callback([&root, json] {
        (void)json;
        nlohmann::json commands = nlohmann::json::array();
        collect(root, "", commands);
        std::cout << nlohmann::json{{"commands", commands}}.dump(2) << '\n';
      });
    }};

}  // namespace
