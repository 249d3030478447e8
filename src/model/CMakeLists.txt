fesctl_module(NAME model DEPS fesctl::poly nlohmann_json::nlohmann_json)
