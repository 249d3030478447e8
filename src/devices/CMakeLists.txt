fesctl_module(NAME devices RECURSE DEPS fesctl::stim Threads::Threads fmt::fmt)
