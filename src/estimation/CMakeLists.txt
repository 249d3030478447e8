fesctl_module(NAME estimation DEPS Eigen3::Eigen)
