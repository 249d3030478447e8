#pragma once
// The operator stop (Ctrl-C, SIGTERM, the live view's stop button) for loops that are built
// without a SessionRequest in reach (the 5 ms ergometer rig inside a session's test
// functions): the command line installs its flag once before the session runs, such a loop
// reads it every tick. Loops that get the flag passed (CadenceLoop, the rigs of the cycling
// and drop-foot sessions) keep using theirs; both are the same flag.
//
// Real-time contract: operator_stop_requested() is two atomic loads: no lock, no
// allocation, no throw.
#include <atomic>

namespace fesctl::runtime {

/// Installs the process's operator-stop flag (nullptr: none, the default).
void install_operator_stop(const std::atomic<bool>* flag) noexcept;
/// The installed flag is set.
bool operator_stop_requested() noexcept;

}  // namespace fesctl::runtime
