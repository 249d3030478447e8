# devices: only for the pulse vocabulary (devices/stimulator.hpp), which is to move into stim.
fesctl_module(NAME stim DEPS fesctl::config fesctl::devices)
