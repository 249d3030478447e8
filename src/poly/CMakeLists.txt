fesctl_module(NAME poly DEPS Eigen3::Eigen Boost::headers)
