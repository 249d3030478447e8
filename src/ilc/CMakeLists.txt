fesctl_module(NAME ilc DEPS Eigen3::Eigen)
