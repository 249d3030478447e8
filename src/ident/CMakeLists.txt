fesctl_module(NAME ident DEPS fesctl::model Eigen3::Eigen PkgConfig::MATIO fmt::fmt)
