fesctl_module(NAME simulation DEPS fesctl::plants fesctl::devices fesctl::estimation nlohmann_json::nlohmann_json)
