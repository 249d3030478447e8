fesctl_module(NAME simulation DEPS fesctl::plants fesctl::devices)
