fesctl_module(NAME stim DEPS fesctl::config)
