fesctl_module(NAME devices DEPS Threads::Threads Boost::headers fmt::fmt)
