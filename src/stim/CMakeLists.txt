fesctl_module(NAME stim DEPS PkgConfig::TOMLPP)
