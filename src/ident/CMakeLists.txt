fesctl_module(NAME ident DEPS fesctl::model Eigen3::Eigen PkgConfig::MATIO PkgConfig::ZLIB fmt::fmt)
