fesctl_module(NAME runtime DEPS fesctl::devices PkgConfig::MATIO fmt::fmt)
