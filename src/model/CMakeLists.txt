fesctl_module(NAME model DEPS fesctl::poly)
