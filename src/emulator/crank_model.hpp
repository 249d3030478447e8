#pragma once
// What the emulated MOTOmed measures: a crank driven by the stimulation the emulated
// stimulator delivers. Two models:
//   "simple"  the one-degree-of-freedom VirtualCrank (virtual_crank.hpp), with a passive
//             motor;
//   "S1"/"S2" the virtual FES cyclist of plants/ (rider + trike on an isotonic trainer,
//             muscles on the stimulator channels of the preset subject); MOTOmed gear g
//             sets the trainer resistance to gear_resistance_Nms * g, and the passive
//             "motor" holds the cadence by re-starting the rider at the set speed.
#include <cstdint>
#include <memory>
#include <string>

#include "fesctl/devices/stimulator.hpp"
#include "fesctl/emulator/virtual_crank.hpp"

namespace fesctl::emulator {

class CrankModel {
 public:
  virtual ~CrankModel() = default;
  /// Simulates up to t_s; pulses delivered since the last call act from their time on.
  virtual void advance_to(double t_s) = 0;
  /// A pulse on stimulator channel `channel` (0-based) at the current time.
  virtual void deliver(int channel, const devices::ChannelPulse& pulse) = 0;
  virtual void set_gear(int gear) = 0;
  virtual void set_passive(bool passive, double speed_rpm) = 0;
  virtual double angle_deg() const = 0;  ///< left crank from 12 o'clock, [0, 360)
  virtual double speed_rpm() const = 0;
  virtual double torque_Nm() const = 0;  ///< + the rider drives, - the motor drives
  virtual double total_charge_uC() const = 0;
};

/// Builds the model named `rider` (a cyclist starts at `initial_cadence_rpm`, as if the
/// therapist had brought the crank up to speed, with torque noise from `seed`) ("simple",
/// or a plants preset "S1", "S2"); throws
/// std::invalid_argument naming an unknown rider.
std::unique_ptr<CrankModel> make_crank_model(const std::string& rider,
                                             const VirtualCrankParameters& simple = {},
                                             double gear_resistance_Nms = 0.05,
                                             double initial_cadence_rpm = 0.0,
                                             std::uint64_t seed = 1);

}  // namespace fesctl::emulator
