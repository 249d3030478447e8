fesctl_module(NAME design DEPS fesctl::model fesctl::poly Eigen3::Eigen PkgConfig::TOMLPP)
