fesctl_module(NAME emulator DEPS fesctl::devices Threads::Threads fmt::fmt)
