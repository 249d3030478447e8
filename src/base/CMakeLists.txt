# The bottom module: unit conversions, checks and real-time utilities (priority-inheritance
# mutex, real-time thread, lock-free hand-offs between threads). It knows nothing of FES and
# depends on nothing of fesctl.
fesctl_module(NAME base DEPS Threads::Threads TEST_LABELS unit threaded)
