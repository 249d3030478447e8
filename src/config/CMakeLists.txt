fesctl_module(NAME config DEPS PkgConfig::TOMLPP fmt::fmt nlohmann_json::nlohmann_json)
