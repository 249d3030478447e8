#pragma once
// The RehaStim (ScienceMode1) as its protocol document describes it, driven by explicit
// time: channel-list init / update / stop and single pulses, each answered by a one-byte
// acknowledge (bit 0 = 1 ok); checksum errors and out-of-range values are NACKed.
// The init is checked against (5.30) t2 >= 1.5 ms * max(n_A, n_B) and, for single pulses,
// (5.31) t1 >= t2 + 1.5 ms; an update asking for pulse groups that (5.31) does not allow
// for the initialised t1/t2 is NACKed. t1 range 3..1023.5 ms, t2 range 3..16 ms (thesis
// §5.5.1). The list is processed every t1 (one-shot: once per update when MT = 0).
// ScienceMode1 has no watchdog: the device keeps stimulating when the PC goes silent.
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "fesctl/devices/sm1_codec.hpp"
#include "fesctl/emulator/crank_model.hpp"

namespace fesctl::emulator {

struct Rehastim1DeviceStats {
  std::uint64_t commands = 0;
  std::uint64_t acks = 0;
  std::uint64_t nacks = 0;
  std::uint64_t list_passes = 0;
  std::uint64_t single_pulses = 0;
  double last_pulse_t_s = -1.0;
};

class Rehastim1Device {
 public:
  explicit Rehastim1Device(const std::string& rider = "simple")
      : crank_(make_crank_model(rider)) {}
  /// A device whose pulses drive `crank`, a model shared with another emulated device
  /// (SharedCrankModel: the MOTOmed of a RehaStim2 that reports this crank); throws
  /// std::invalid_argument when it is null.
  explicit Rehastim1Device(std::shared_ptr<CrankModel> crank);
  void receive(std::span<const std::uint8_t> bytes, double t_s);
  void tick(double t_s);
  std::vector<std::uint8_t> take_output();
  bool initialised() const noexcept { return initialised_; }
  bool stimulating() const noexcept { return stimulating_; }
  const devices::sm1::Init& channel_list() const noexcept { return init_; }
  const devices::sm1::Update& pulses() const noexcept { return update_; }
  const Rehastim1DeviceStats& stats() const noexcept { return stats_; }
  const devices::sm1::DecoderCounters& decoder_counters() const noexcept {
    return decoder_.counters();
  }
  const CrankModel& crank() const noexcept { return *crank_; }

 private:
  void handle(const devices::sm1::Command& c, double t_s);
  void reply(devices::sm1::Ident ident, bool ok);
  void list_pass(double t_s);

  devices::sm1::CommandDecoder decoder_;
  std::vector<std::uint8_t> out_;
  bool initialised_ = false;
  bool stimulating_ = false;
  devices::sm1::Init init_{};
  devices::sm1::Update update_{};
  double next_pass_s_ = 0.0;
  std::uint64_t pass_index_ = 0;
  std::shared_ptr<CrankModel> crank_;
  Rehastim1DeviceStats stats_{};
};

}  // namespace fesctl::emulator
