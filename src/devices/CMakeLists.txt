fesctl_module(NAME devices DEPS Threads::Threads fmt::fmt)
