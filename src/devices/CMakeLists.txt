fesctl_module(NAME devices DEPS fesctl::base Threads::Threads fmt::fmt TEST_LABELS unit threaded)
