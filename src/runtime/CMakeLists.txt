fesctl_module(NAME runtime DEPS fesctl::base fesctl::devices fesctl::stim fesctl::control PkgConfig::MATIO fmt::fmt
              nlohmann_json::nlohmann_json
              TEST_LABELS unit threaded)
