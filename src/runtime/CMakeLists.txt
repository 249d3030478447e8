fesctl_module(NAME runtime DEPS fesctl::base fesctl::devices fesctl::stim fesctl::control PkgConfig::MATIO fmt::fmt
              TEST_LABELS unit threaded)
