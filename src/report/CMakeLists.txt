fesctl_module(NAME report DEPS fmt::fmt)
