fesctl_module(NAME runtime DEPS fesctl::devices fesctl::stim PkgConfig::MATIO fmt::fmt)
