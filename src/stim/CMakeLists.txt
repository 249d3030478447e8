fesctl_module(NAME stim DEPS fesctl::config nlohmann_json::nlohmann_json)
