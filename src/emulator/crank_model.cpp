#include "fesctl/emulator/crank_model.hpp"

#include <array>
#include <cmath>
#include <stdexcept>

#include "fesctl/plants/virtual_cyclist.hpp"

namespace fesctl::emulator {
namespace {

constexpr double kPi = 3.14159265358979323846;

class SimpleCrank final : public CrankModel {
 public:
  explicit SimpleCrank(const VirtualCrankParameters& p) : crank_(p) {}
  void advance_to(double t_s) override {
    if (t_s > t_s_) {
      crank_.step(t_s - t_s_);
      t_s_ = t_s;
    }
  }
  void deliver(int, const devices::ChannelPulse& p) override {
    const int n = static_cast<int>(p.mode) + 1;  // doublet / triplet: 2 / 3 pulses
    for (int k = 0; k < n; ++k) crank_.deliver_pulse(p.current_mA, p.pulse_width_us);
  }
  void set_gear(int gear) override { crank_.set_gear(gear); }
  void set_passive(bool passive, double rpm) override { crank_.set_passive(passive, rpm); }
  double angle_deg() const override { return crank_.angle_deg(); }
  double speed_rpm() const override { return crank_.speed_rpm(); }
  double torque_Nm() const override { return crank_.torque_Nm(); }
  double total_charge_uC() const override { return crank_.total_charge_uC(); }

 private:
  VirtualCrank crank_;
  double t_s_ = 0.0;
};

class CyclistCrank final : public CrankModel {
 public:
  CyclistCrank(plants::VirtualCyclist cyclist, double gear_resistance_Nms)
      : cyclist_(std::move(cyclist)), gear_resistance_Nms_(gear_resistance_Nms) {}
  void advance_to(double t_s) override {
    if (!(t_s > t_s_)) return;
    cyclist_.advance(t_s - t_s_, pending_);
    pending_ = {};
    t_s_ = t_s;
    if (passive_) cyclist_.start(cyclist_.true_crank_angle_rad(), passive_rpm_);
  }
  void deliver(int channel, const devices::ChannelPulse& p) override {
    if (channel < 0 || channel >= devices::kMaxStimChannels) return;
    pending_[static_cast<std::size_t>(channel)] = p;
    charge_uC_ += (static_cast<int>(p.mode) + 1) * p.current_mA * p.pulse_width_us * 1e-3;
  }
  void set_gear(int gear) override { cyclist_.set_resistance(gear_resistance_Nms_ * gear); }
  void set_passive(bool passive, double rpm) override {
    passive_ = passive;
    passive_rpm_ = rpm;
  }
  double angle_deg() const override {
    // plants: 0 = right crank at top; MOTOmed: left crank from 12 o'clock.
    double a = std::fmod(cyclist_.crank_angle_rad() + kPi, 2.0 * kPi) * 180.0 / kPi;
    return a < 0.0 ? a + 360.0 : a;
  }
  double speed_rpm() const override { return cyclist_.cadence_rpm(); }
  double torque_Nm() const override { return cyclist_.active_torque_Nm(); }
  double total_charge_uC() const override { return charge_uC_; }

 private:
  plants::VirtualCyclist cyclist_;
  double gear_resistance_Nms_;
  std::array<devices::ChannelPulse, devices::kMaxStimChannels> pending_{};
  double t_s_ = 0.0;
  double charge_uC_ = 0.0;
  bool passive_ = false;
  double passive_rpm_ = 0.0;
};

}  // namespace

std::unique_ptr<CrankModel> make_crank_model(const std::string& rider,
                                             const VirtualCrankParameters& simple,
                                             double gear_resistance_Nms,
                                             double initial_cadence_rpm, std::uint64_t seed) {
  if (rider == "simple") return std::make_unique<SimpleCrank>(simple);
  try {
    plants::VirtualCyclist cyclist = plants::VirtualCyclist::preset(rider, seed);
    if (initial_cadence_rpm != 0.0) cyclist.start(0.0, initial_cadence_rpm);
    return std::make_unique<CyclistCrank>(std::move(cyclist), gear_resistance_Nms);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("--rider " + rider + ": not 'simple' nor a preset subject (" +
                                e.what() + ")");
  }
}

}  // namespace fesctl::emulator
