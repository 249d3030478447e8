fesctl_module(NAME plants DEPS fesctl::stim fesctl::model Eigen3::Eigen PkgConfig::TOMLPP)
