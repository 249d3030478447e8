fesctl_module(NAME control DEPS fesctl::design)
