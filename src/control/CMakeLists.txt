fesctl_module(NAME control DEPS fesctl::design fesctl::ident fmt::fmt)
