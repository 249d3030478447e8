fesctl_module(NAME design DEPS fesctl::config fesctl::model fesctl::poly Eigen3::Eigen)
