fesctl_module(NAME config DEPS PkgConfig::TOMLPP fmt::fmt)
