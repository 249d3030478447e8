#include "fesctl/sessions/common/cycling_rig.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "fesctl/runtime/signal_recorder.hpp"

namespace fesctl::sessions {

devices::ChannelListConfig channel_list_config(const stim::PatternSettings& settings, double frequency_Hz) {
  devices::ChannelListConfig c;
  c.main_period_ms = 1000.0 / frequency_Hz;
  int n_a = 0, n_b = 0;
  for (const stim::ChannelSettings& ch : settings.channels) {
    if (c.active[ch.channel]) continue;
    c.active[ch.channel] = true;
    ++(ch.channel < 4 ? n_a : n_b);
  }
  c.group_period_ms = std::max(c.group_period_ms, 1.5 * std::max(n_a, n_b));
  return c;
}

CyclingRig::CyclingRig(SessionDevices& devices, stim::PatternSettings settings, const CyclingRigSettings& rig_settings,
                       std::string log_dir, const std::atomic<bool>* stop_flag)
    : devices_(devices), settings_(rig_settings), log_dir_(std::move(log_dir)), stop_flag_(stop_flag) {
  if (!devices_.stimulator || !devices_.ergometer || !devices_.clock) {
    throw std::invalid_argument("cycling rig: the devices need a stimulator, an ergometer and a clock");
  }
  channel_config_ = channel_list_config(settings, settings_.stimulation_frequency_Hz);
  for (const stim::ChannelSettings& c : settings.channels) {
    channel_count_ = std::max(channel_count_, c.channel + 1);
  }
  currents_mA_.assign(static_cast<std::size_t>(channel_count_), 0.0);
  for (const stim::ChannelSettings& c : settings.channels) currents_mA_[c.channel] = c.current_mA;
  // What the link adds between the crank sample and the pulse (hardware: the sample's age
  // and the wait for the next channel-list pass) is latency the pattern rotation (4.4)
  // must compensate like the muscles' own; the simulated devices add none.
  link_latency_s_ = devices_.stimulator->delivery_latency_s(channel_config_) + devices_.ergometer->sample_age_s();
  for (stim::ChannelSettings& c : settings.channels) c.latency_s += link_latency_s_;
  settings.validate();
  pattern_ = std::make_unique<stim::StimulationPattern>(settings);
  adapter_ = std::make_unique<runtime::StimPatternAdapter>(*pattern_);
  // The safety supervisor's configuration check, once up front (and again before each trial).
  runtime::SafetySupervisor(settings_.safety).check_configuration(channel_config_, currents_mA_);

  runtime::LoopOptions lo;
  lo.stim_period_s = settings_.Ts_s;
  lo.controller_every = 1;  // cadence control at the stimulation period (50 ms)
  lo.channel_count = channel_count_;
  lo.stop_flag = stop_flag;
  runtime::LoopDevices dev{*devices_.stimulator, *devices_.ergometer, nullptr};
  loop_ = std::make_unique<runtime::CadenceLoop>(dev, *devices_.clock, *adapter_, lo);
  devices_.ergometer->set_mode(devices::ErgometerMode::isotonic);
}

TrialRecord CyclingRig::run_trial(const std::string& name, runtime::IntensityCommand& command,
                                  const runtime::StepSchedule& reference_rpm,
                                  const runtime::StepSchedule& resistance_factor, double duration_s) {
  const auto wall_start = std::chrono::steady_clock::now();
  // Device units for the trainer.
  std::vector<runtime::Step> steps;
  for (const runtime::Step& s : resistance_factor.steps()) steps.push_back({s.t_s, s.value * settings_.nominal_resistance});
  const runtime::StepSchedule resistance(resistance_factor.initial() * settings_.nominal_resistance, steps);

  TrialRecord rec;
  if (simulation::SimulatedWorld* world = devices_.world.get()) {
    // A trial that diverged leaves NaN in the rider; the next one would stop at once with a
    // bare invalid_sample at 0 s. It is refused instead, saying why.
    if (!world->cyclist().state_finite()) {
      throw std::runtime_error(
          fmt::format("trial '{}' not run: the virtual rider's state is no longer finite after the previous "
                      "trial (it diverged)",
                      name));
    }
    // Bring the crank up to speed (in the lab: the therapist or the trike's motor).
    world->cyclist().set_resistance(resistance.initial());
    world->cyclist().start(world->cyclist().true_crank_angle_rad(), settings_.initial_cadence_rpm);
  } else {
    rec.spun_up = spin_up(resistance.initial(), rec.spin_up_s);
  }
  pattern_->reset();

  rec.name = name;
  rec.csv_path = log_dir_ + "/" + name + ".csv";
  rec.mat_path = log_dir_ + "/" + name + ".mat";
  runtime::RecorderOptions ro;
  ro.csv_path = rec.csv_path;
  ro.mat_path = rec.mat_path;
  ro.capacity_rows = static_cast<std::size_t>(std::ceil(duration_s / settings_.Ts_s)) + 2;
  ro.wait_when_full = devices_.clock->simulated();  // no deadline: a complete journal instead
  runtime::SignalRecorder recorder(runtime::CadenceLoop::channel_names(channel_count_), ro);
  runtime::SafetySupervisor supervisor(settings_.safety);
  runtime::TrialProgram program{command, reference_rpm, resistance, duration_s};
  rec.loop = loop_->run(program, supervisor, channel_config_, currents_mA_, &recorder);
  recorder.close();
  rec.log_rows_dropped = recorder.ring_dropped_rows();

  const auto copy = [&](const char* channel) {
    const auto c = recorder.column(channel);
    return std::vector<double>(c.begin(), c.end());
  };
  rec.t_s = copy("t_s");
  rec.angle_rad = copy("angle_rad");
  rec.cadence_rpm = copy("cadence_rpm");
  rec.reference_rpm = copy("reference_rpm");
  rec.pulse_width_us = copy("pulse_width_us");
  rec.resistance = copy("resistance");
  rec.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return rec;
}

bool CyclingRig::spin_up(double resistance, double& elapsed_s) {
  constexpr double kPoll_s = 0.02;       // the MOTOmed reports at 50 Hz
  constexpr double kTolerance_rpm = 3.0;
  constexpr double kHold_s = 0.5;
  const double target_rpm = settings_.initial_cadence_rpm;
  devices::Ergometer& ergometer = *devices_.ergometer;
  runtime::Clock& clock = *devices_.clock;
  ergometer.set_resistance(resistance);
  ergometer.set_motor_cadence_rpm(target_rpm);
  ergometer.set_mode(devices::ErgometerMode::passive);
  const double t0 = clock.now_s();
  double t = t0, held_since = -1.0;
  bool reached = false;
  while (t - t0 < settings_.spin_up_timeout_s) {
    t += kPoll_s;
    clock.sleep_until(t);
    if (ergometer.faulted() || (stop_flag_ != nullptr && stop_flag_->load())) break;
    const devices::CrankSample s = ergometer.read();
    if (s.valid && std::abs(s.cadence_rpm - target_rpm) <= kTolerance_rpm) {
      if (held_since < 0.0) held_since = t;
      if (t - held_since >= kHold_s) {
        reached = true;
        break;
      }
    } else {
      held_since = -1.0;
    }
  }
  ergometer.set_mode(devices::ErgometerMode::isotonic);
  elapsed_s = clock.now_s() - t0;
  return reached;
}

}  // namespace fesctl::sessions
