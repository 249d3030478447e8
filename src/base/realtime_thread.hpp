#pragma once
// Raises the calling thread to SCHED_FIFO at `priority` (1..99) so that a port thread keeps
// its watchdog schedule on a loaded machine. Needs CAP_SYS_NICE or an rtprio limit
// (/etc/security/limits.conf: "@dialout - rtprio 50"); returns false, changing nothing,
// when not permitted. priority <= 0 does nothing and returns false.
namespace fesctl::base {

bool make_current_thread_realtime(int priority) noexcept;

}  // namespace fesctl::base
