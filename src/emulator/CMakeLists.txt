fesctl_module(NAME emulator DEPS fesctl::devices fesctl::plants Threads::Threads fmt::fmt)
