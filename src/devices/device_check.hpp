#pragma once
// The safe self-test behind `fesctl devices check`: it never delivers current.
//
// ScienceMode2: handshake (Init/InitAck), GetStimulationMode, a one-channel channel list
// initialised with zero current, started/updated with zero current (optionally kept
// running for soak_s seconds to measure the watchdog/update gaps), mode query, stop, mode
// query. ScienceMode1 (no handshake or queries exist): channel-list init, zero-current
// updates, stop, each acknowledged.
#include <cstdint>
#include <string>
#include <vector>

#include "fesctl/devices/gap_statistics.hpp"
#include "fesctl/devices/sm2_frame.hpp"

namespace fesctl::devices {

struct DeviceCheckOptions {
  std::string port;
  int protocol = 2;      ///< 1 or 2
  double idle_s = 0.0;   ///< after the handshake, stay idle (watchdogs only) this long
  double soak_s = 0.0;   ///< keep the zero-current list running this long
  int channel = 1;       ///< 1..8
  void validate() const;
};

struct DeviceCheckStep {
  std::string name;
  bool ok = false;
  std::string detail;
  double elapsed_ms = 0.0;
};

struct DeviceCheckReport {
  bool passed = false;
  std::vector<DeviceCheckStep> steps;
  int protocol_version = -1;     ///< SM2 Init data byte
  bool low_latency = false;
  bool realtime = false;         ///< the port thread got SCHED_FIFO
  std::uint64_t packets_sent = 0;
  std::uint64_t updates_sent = 0;
  std::uint64_t watchdogs_sent = 0;
  std::uint64_t ack_timeouts = 0;
  std::uint64_t resends = 0;
  std::uint64_t nacks = 0;
  sm2::DecoderCounters decoder{};
  GapStatistics tx_gaps{};
  std::string fault;             ///< latched fault text, empty if none
};

/// Runs the self-test; never throws for device problems (they are reported as failed
/// steps); throws std::invalid_argument for bad options.
DeviceCheckReport run_device_check(const DeviceCheckOptions& options);

}  // namespace fesctl::devices
