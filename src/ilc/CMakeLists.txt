fesctl_module(NAME ilc DEPS fesctl::model Eigen3::Eigen)
