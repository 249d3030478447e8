fesctl_module(NAME devices RECURSE DEPS fesctl::base fesctl::stim Threads::Threads fmt::fmt TEST_LABELS unit threaded)
