#include "fesctl/sessions/isotonic_rig.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "fesctl/devices/channel_list_timing.hpp"
#include "fesctl/devices/device_spec.hpp"
#include "fesctl/plants/cyclist_parameters.hpp"
#include "fesctl/plants/virtual_cyclist.hpp"
#include "fesctl/runtime/signal_recorder.hpp"
#include "fesctl/stim/crank_angle.hpp"
#include "fesctl/stim/pattern_file.hpp"

namespace fesctl::sessions {

stim::PatternSettings session_pattern(const IsotonicConfig& config,
                                      const stim::PatternSettings* subject_pattern) {
  stim::PatternSettings p;
  if (!config.stimulation.channels.empty()) {
    for (std::size_t i = 0; i < config.stimulation.channels.size(); ++i) {
      const ChannelSetting& c = config.stimulation.channels[i];
      stim::ChannelSettings s;
      s.name = c.muscle;
      if (!stim::muscle_from_name(c.muscle, s.muscle, s.side)) {
        s.muscle = stim::MuscleGroup::other;
        s.side = stim::Side::right;
      }
      s.channel = static_cast<int>(i);
      s.start_rad = stim::wrap_angle(stim::deg_to_rad(c.start_deg));
      s.stop_rad = stim::wrap_angle(stim::deg_to_rad(c.stop_deg));
      s.current_mA = c.current_mA;
      s.latency_s = config.stimulation.latency_ms / 1000.0;
      s.limits.max_current_mA = config.safety.max_current_mA;
      s.limits.max_pulse_width_us = config.safety.max_pulse_width_us;
      s.limits.max_frequency_Hz = config.safety.max_frequency_Hz;
      p.channels.push_back(s);
    }
  } else if (subject_pattern != nullptr) {
    p = *subject_pattern;
    for (stim::ChannelSettings& s : p.channels) {
      s.limits.max_current_mA = std::min(s.limits.max_current_mA, config.safety.max_current_mA);
      s.limits.max_pulse_width_us = std::min(s.limits.max_pulse_width_us, config.safety.max_pulse_width_us);
    }
  } else {
    throw std::invalid_argument(
        "stimulation.channel: no channels given, and only a virtual subject brings its own pattern");
  }
  p.decision_period_s = config.Ts_s();
  p.stimulation_period_decisions = 1;
  p.validate();
  return p;
}

namespace {

/// The channel list of the session's pattern: main period t1 = 1/f; the inter-pulse
/// period t2 is the larger of the default and what (5.30) t2 >= 1.5 ms * max(n_chA, n_chB)
/// asks of the RehaStim for these channels (6 channels: 4 on module A -> t2 = 6 ms); with
/// single pulses (5.31) t1 >= t2 + 1.5 ms then holds for any t1 >= 7.5 ms. The RehaStim2
/// does not use t2 for single pulses, the simulated stimulator not at all.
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

}  // namespace

IsotonicRig::IsotonicRig(const IsotonicConfig& config, const std::string& device_spec,
                         const std::string& log_dir, const std::atomic<bool>* stop_flag)
    : config_(config), log_dir_(log_dir), stop_flag_(stop_flag) {
  config_.validate();
  std::optional<plants::VirtualSubject> subject;
  const devices::DeviceSpec spec = devices::parse_device_spec(device_spec);
  if (spec.kind == devices::DeviceKind::sim) {
    try {
      subject = plants::subject_preset(config_.subject);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(fmt::format("subject = '{}': {}", config_.subject, e.what()));
    }
    world_ = std::make_unique<simulation::SimulatedWorld>(
        plants::VirtualCyclist(subject->cyclist, config_.seed));
    stimulator_ = std::make_shared<simulation::SimulatedStimulator>(*world_);
    ergometer_ = std::make_shared<simulation::SimulatedErgometer>(*world_);
    clock_ = std::make_unique<WorldClock>(*world_);
    nominal_resistance_ = config_.nominal_resistance.value_or(subject->cyclist.nominal_resistance_Nms);
  } else {
    if (config_.stimulation.channels.empty()) {
      throw std::invalid_argument(fmt::format(
          "--devices {}: stimulation.channel entries are required with hardware (only a virtual subject brings its own pattern)",
          device_spec));
    }
    // Everything that can be checked without hardware is checked before a port is opened.
    if (!spec.has_stimulator()) {
      throw std::invalid_argument(fmt::format(
          "--devices {}: the isotonic session needs a stimulator; a MOTOmed link alone has none "
          "(join it to a RehaStim: rehastim1:PORT+{})",
          device_spec, device_spec));
    }
    if (!spec.has_crank()) {
      throw std::invalid_argument(fmt::format(
          "--devices {}: the isotonic session needs a crank sensor / trainer, and the RehaStim "
          "(ScienceMode1) has none; add the MOTOmed of a RehaStim2 on its own port: {}+motomed:PORT",
          device_spec, device_spec));
    }
    const stim::PatternSettings checked = session_pattern(config_, nullptr);
    if (spec.kind == devices::DeviceKind::rehastim1) {
      // (5.30)-(5.31) for the session's channels, as Rehastim1Stimulator::start() will check them
      (void)devices::check_sm1_channel_list(channel_list_config(checked, config_.stimulation.frequency_Hz));
    }
    if (config_.initial_cadence_rpm > devices::kMotomedMaxSpeed_rpm) {
      throw std::invalid_argument(fmt::format(
          "initial_cadence_rpm = {}: the MOTOmed's motor brings the crank up to speed, at most {} rpm",
          config_.initial_cadence_rpm, devices::kMotomedMaxSpeed_rpm));
    }
    devices::HardwareDevices hw = devices::open_devices(spec);
    if (!hw.ergometer) {
      throw std::invalid_argument(fmt::format(
          "--devices {}: the isotonic session needs a crank sensor / trainer, this device has none", device_spec));
    }
    stimulator_ = hw.stimulator;
    ergometer_ = hw.ergometer;
    clock_ = std::make_unique<runtime::SteadyClock>();
    nominal_resistance_ = config_.nominal_resistance.value_or(1.0);
  }
  stim::PatternSettings settings = session_pattern(config_, subject ? &subject->pattern : nullptr);
  channel_config_ = channel_list_config(settings, config_.stimulation.frequency_Hz);
  for (const stim::ChannelSettings& c : settings.channels) {
    channel_count_ = std::max(channel_count_, c.channel + 1);
  }
  currents_mA_.assign(static_cast<std::size_t>(channel_count_), 0.0);
  for (const stim::ChannelSettings& c : settings.channels) currents_mA_[c.channel] = c.current_mA;
  // What the link adds between the crank sample and the pulse (hardware: the sample's age
  // and the wait for the next channel-list pass) is latency the pattern rotation (4.4)
  // must compensate like the muscles' own; the simulated devices add none.
  link_latency_s_ = stimulator_->delivery_latency_s(channel_config_) + ergometer_->sample_age_s();
  for (stim::ChannelSettings& c : settings.channels) c.latency_s += link_latency_s_;
  settings.validate();
  pattern_ = std::make_unique<stim::StimulationPattern>(settings);
  adapter_ = std::make_unique<runtime::StimPatternAdapter>(*pattern_);
  // The safety supervisor's configuration check, once up front (and again before each test).
  runtime::SafetySupervisor(config_.safety).check_configuration(channel_config_, currents_mA_);

  runtime::LoopOptions lo;
  lo.stim_period_s = config_.Ts_s();
  lo.controller_every = 1;  // cadence control at the stimulation period (50 ms)
  lo.channel_count = channel_count_;
  lo.stop_flag = stop_flag;
  runtime::LoopDevices dev{*stimulator_, *ergometer_, nullptr};
  loop_ = std::make_unique<runtime::CadenceLoop>(dev, *clock_, *adapter_, lo);
  ergometer_->set_mode(devices::ErgometerMode::isotonic);
}

TestRecord IsotonicRig::run_test(const std::string& name, runtime::IntensityCommand& command,
                                 const runtime::StepSchedule& reference_rpm,
                                 const runtime::StepSchedule& resistance_factor, double duration_s) {
  const auto wall_start = std::chrono::steady_clock::now();
  // Device units for the trainer.
  std::vector<runtime::Step> steps;
  for (const runtime::Step& s : resistance_factor.steps()) steps.push_back({s.t_s, s.value * nominal_resistance_});
  const runtime::StepSchedule resistance(resistance_factor.initial() * nominal_resistance_, steps);

  TestRecord rec;
  if (world_) {
    // Bring the crank up to speed (in the lab: the therapist or the trike's motor).
    world_->cyclist().set_resistance(resistance.initial());
    world_->cyclist().start(world_->cyclist().true_crank_angle_rad(), config_.initial_cadence_rpm);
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
  ro.capacity_rows = static_cast<std::size_t>(std::ceil(duration_s / config_.Ts_s())) + 2;
  runtime::SignalRecorder recorder(runtime::CadenceLoop::channel_names(channel_count_), ro);
  runtime::SafetySupervisor supervisor(config_.safety);
  runtime::TestProgram program{command, reference_rpm, resistance, duration_s};
  rec.loop = loop_->run(program, supervisor, channel_config_, currents_mA_, &recorder);
  recorder.close();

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

bool IsotonicRig::spin_up(double resistance, double& elapsed_s) {
  constexpr double kPoll_s = 0.02;       // the MOTOmed reports at 50 Hz
  constexpr double kTolerance_rpm = 3.0;
  constexpr double kHold_s = 0.5;
  const double target_rpm = config_.initial_cadence_rpm;
  ergometer_->set_resistance(resistance);
  ergometer_->set_motor_cadence_rpm(target_rpm);
  ergometer_->set_mode(devices::ErgometerMode::passive);
  const double t0 = clock_->now_s();
  double t = t0, held_since = -1.0;
  bool reached = false;
  while (t - t0 < config_.spin_up_timeout_s) {
    t += kPoll_s;
    clock_->sleep_until(t);
    if (ergometer_->faulted() || (stop_flag_ != nullptr && stop_flag_->load())) break;
    const devices::CrankSample s = ergometer_->read();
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
  ergometer_->set_mode(devices::ErgometerMode::isotonic);
  elapsed_s = clock_->now_s() - t0;
  return reached;
}

}  // namespace fesctl::sessions
