# The bottom module: unit conversions, checks and real-time utilities (priority-inheritance
# mutex, real-time thread). It knows nothing of FES and depends on nothing of fesctl.
fesctl_module(NAME base DEPS Threads::Threads)
