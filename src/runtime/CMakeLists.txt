fesctl_module(NAME runtime DEPS $<TARGET_NAME_IF_EXISTS:fesctl_devices> PkgConfig::MATIO fmt::fmt)
