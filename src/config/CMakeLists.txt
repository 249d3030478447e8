fesctl_module(NAME config DEPS fesctl::base PkgConfig::TOMLPP fmt::fmt nlohmann_json::nlohmann_json)
