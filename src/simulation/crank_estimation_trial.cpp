#include "fesctl/simulation/crank_estimation_trial.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "fesctl/devices/ergometer_calibration.hpp"
#include "fesctl/estimation/crank_ekf.hpp"
#include "fesctl/estimation/passive_torque_table.hpp"
#include "fesctl/estimation/sector_disk.hpp"
#include "fesctl/plants/cyclist_parameters.hpp"
#include "fesctl/stim/pulse.hpp"
#include "fesctl/plants/motorised_ergometer.hpp"
#include "fesctl/stim/stimulation_pattern.hpp"

namespace fesctl::simulation {

namespace {

constexpr double kEkfStep_s = 0.005;  // t_k (§5.4.3)
constexpr int kStepsPerDecision = 10; // the pattern decides at 20 Hz

estimation::SectorDiskParameters disk_of(const plants::ErgometerParameters& p) {
  estimation::SectorDiskParameters d;
  d.sector_sizes_deg = p.sector_sizes_deg;
  d.first_border_deg = p.first_sector_border_deg;
  d.first_sector_white = p.first_sector_white;
  return d;
}

estimation::CrankEkfParameters ekf_parameters(const CrankEstimationOptions& o, bool sector_disk) {
  estimation::CrankEkfParameters p = sector_disk ? estimation::CrankEkfParameters::configuration1()
                                                 : estimation::CrankEkfParameters::configuration2();
  if (o.k_omega_random_walk_variance >= 0.0) p.Rw(2, 2) = o.k_omega_random_walk_variance;
  return p;
}

/// The virtual ergometer with its rider, the stimulation pattern and the estimator chain
/// of Fig. 5.12 / 5.13, stepped at t_k.
struct Rig {
  Rig(const CrankEstimationOptions& o, bool sector_disk_)
      : subject(plants::subject_preset(o.subject)),
        ergometer(plants::ErgometerParameters{}, plants::VirtualCyclist(subject.cyclist, o.seed)),
        pattern(subject.pattern),
        ekf(ekf_parameters(o, sector_disk_)),
        decoder(disk_of(ergometer.parameters())),
        sector_disk(sector_disk_) {
    const plants::ErgometerTruth& t = ergometer.parameters().truth;
    calibration.k_ma_Nm = t.k_ma_Nm;
    calibration.k_mb_Nm = t.k_mb_Nm;
    calibration.k_lower_a_Nm = t.k_lower_a_Nm;
    calibration.k_lower_b_Nm = t.k_lower_b_Nm;
    calibration.k_upper_a_Nm = t.k_upper_a_Nm;
  }

  void isokinetic(double cadence_rpm) {
    ergometer.set_lower_limit(150);
    ergometer.set_upper_limit(150);
    ergometer.set_cadence_reference(static_cast<int>(std::lround(cadence_rpm / 0.75)));
  }

  /// One filter step; pulse_width_us = 0: no stimulation.
  void step(double pulse_width_us) {
    std::array<stim::ChannelPulse, stim::kMaxStimChannels> pulses{};
    const bool decide = step_index % kStepsPerDecision == 0;
    if (decide && pulse_width_us > 0.0) {
      const plants::VirtualCyclist* r = ergometer.rider();
      pattern.decide(r->true_crank_angle_rad(), r->true_cadence_rpm(), pulse_width_us, pulses);
    }
    ergometer.advance(kEkfStep_s, decide && pulse_width_us > 0.0 ? std::span<const stim::ChannelPulse>(pulses)
                                                                 : std::span<const stim::ChannelPulse>{});
    ++step_index;
    estimation::CrankMeasurement y;
    const plants::ErgometerSerialSample& s = ergometer.last_serial_sample();
    if (s.sequence != last_sequence) {
      last_sequence = s.sequence;
      y.has_serial = true;
      y.cadence_T_rpm = calibration.sensed_cadence_rpm(s.cadence_raw);
      y.motor_moment_Nm = calibration.motor_moment_Nm(s.moment_raw);
      if (s.cadence_raw != 0) direction = s.cadence_raw > 0 ? 1 : -1;
    }
    if (sector_disk) {
      plants::SectorEvent ev;
      while (ergometer.pop_sector_event(ev)) {
        const estimation::SectorAngle a = decoder.on_sector_change(ev.t_s, ev.white, direction);
        if (a.valid) {
          // The border was crossed on average half a poll period before the event: add the
          // angle travelled meanwhile (the estimated cadence, 6 deg/s per rpm).
          y.has_angle = true;
          y.angle_deg = a.angle_deg + 6.0 * ekf.cadence_rpm() * 0.5 * ergometer.parameters().sector_poll_period_s;
        }
      }
    } else {
      // The centre of the 8-bit count (the floor quantiser's mean), 200 Hz = every t_k.
      y.has_angle = true;
      y.angle_deg = (ergometer.absolute_angle_count() + 0.5) * (360.0 / 256.0);
    }
    ekf.step(y);
    last_angle_measurement_deg = y.has_angle ? y.angle_deg : std::numeric_limits<double>::quiet_NaN();
    last_pulse_width_us = pulse_width_us;
  }

  void report(const char* test, const CrankEstimationObserver& on_sample, double active_Nm = kNaN,
              double active_true_Nm = kNaN) const {
    if (!on_sample) return;
    CrankEstimationSample s;
    s.test = test;
    s.sensors = sector_disk ? "sector_disk" : "absolute";
    s.t_s = time_s();
    s.pulse_width_us = last_pulse_width_us;
    s.cadence_T_measured_rpm = calibration.sensed_cadence_rpm(ergometer.last_serial_sample().cadence_raw);
    s.motor_moment_measured_Nm = calibration.motor_moment_Nm(ergometer.last_serial_sample().moment_raw);
    s.angle_measured_deg = last_angle_measurement_deg;
    s.angle_deg = ekf.angle_deg();
    s.angle_true_deg = ergometer.true_angle_deg();
    s.cadence_rpm = ekf.cadence_rpm();
    s.cadence_true_rpm = ergometer.true_cadence_rpm();
    s.k_omega = ekf.k_omega();
    s.k_omega_true = k_omega_true();
    s.motor_moment_Nm = ekf.motor_moment_Nm();
    s.active_torque_Nm = active_Nm;
    s.active_torque_true_Nm = active_true_Nm;
    on_sample(s);
  }
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double last_angle_measurement_deg = kNaN;
  double last_pulse_width_us = 0.0;

  double time_s() const { return ergometer.time_s(); }
  double angle_error_deg() const {
    return estimation::wrap_degrees_signed(ekf.angle_deg() - ergometer.true_angle_deg());
  }
  /// omega / omega_T, the factor the EKF estimates.
  double k_omega_true() const { return ergometer.true_cadence_rpm() / ergometer.sensed_cadence_rpm(); }

  plants::VirtualSubject subject;
  plants::MotorisedErgometer ergometer;
  stim::StimulationPattern pattern;
  estimation::CrankEkf ekf;
  estimation::SectorDiskDecoder decoder;
  devices::ErgometerCalibration calibration;
  bool sector_disk;
  long step_index = 0;
  std::uint32_t last_sequence = 0;
  int direction = 1;
};

struct Sample {
  double t_s, error_deg, cadence_error_rpm, true_cadence_rpm;
};

double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (const double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

}  // namespace

CrankEstimationTest run_crank_estimation_test(const CrankEstimationOptions& o, char test, bool sector_disk,
                                              const CrankEstimationObserver& on_sample) {
  if (test != 'A' && test != 'B') throw std::invalid_argument(std::string("crank estimation: test ") + test + " is not A or B");
  Rig rig(o, sector_disk);
  rig.ergometer.start(0.0, 0.0);
  rig.isokinetic(40.0);
  std::vector<Sample> samples;
  std::vector<double> k_est_passive, k_true_passive, k_est_active, k_true_active, k_est_end, k_true_end;
  const int steps = static_cast<int>(std::lround(o.test_duration_s / kEkfStep_s));
  const plants::ErgometerTruth& truth = rig.ergometer.parameters().truth;
  const devices::ErgometerCalibration& cal = rig.calibration;
  for (int l = 0; l < steps; ++l) {
    const double t = rig.time_s();
    double pw = 0.0;
    if (test == 'A') {
      if (t >= 15.0 && t < 32.0) pw = rig.subject.nominal_pulse_width_us;
    } else {
      if (l == static_cast<int>(6.0 / kEkfStep_s)) {
        rig.ergometer.set_lower_limit(cal.lower_limit_setting(-1.0));  // lb_m = 0
        rig.ergometer.set_upper_limit(0);
        rig.ergometer.set_cadence_reference(0);
        rig.ergometer.set_static_compensation(cal.static_compensation_setting(3.0));  // scm = 9
      }
      const auto& w = o.test_b_pulse_widths_us;
      // A cyclist changes speed gradually: 3 s ramps between the levels.
      auto ramp = [](double t0, double x) { return std::clamp((x - t0) / 3.0, 0.0, 1.0); };
      pw = w[0] + (w[1] - w[0]) * ramp(16.0, t) + (w[2] - w[1]) * ramp(26.0, t);
    }
    (void)truth;
    rig.step(pw);
    rig.report(test == 'A' ? "A" : "B", on_sample);
    const double tn = rig.time_s();
    samples.push_back({tn, rig.angle_error_deg(), rig.ekf.cadence_rpm() - rig.ergometer.true_cadence_rpm(),
                       rig.ergometer.true_cadence_rpm()});
    const double k_true = rig.k_omega_true();
    if (tn >= 8.0 && tn < 15.0) {
      k_est_passive.push_back(rig.ekf.k_omega());
      k_true_passive.push_back(k_true);
    }
    if (tn >= 20.0 && tn < 32.0) {
      k_est_active.push_back(rig.ekf.k_omega());
      k_true_active.push_back(k_true);
    }
    if (tn >= o.test_duration_s - 2.0) {
      k_est_end.push_back(rig.ekf.k_omega());
      k_true_end.push_back(k_true);
    }
  }
  CrankEstimationTest r;
  r.name = std::string(1, test);
  r.sensors = sector_disk ? "sector_disk" : "absolute";
  // Convergence: the step after the last one whose error reached the threshold.
  std::size_t first = 0;
  for (std::size_t i = 0; i < samples.size(); ++i)
    if (std::abs(samples[i].error_deg) >= o.angle_threshold_deg) first = i + 1;
  r.converged = first < samples.size() && samples[first].t_s < o.test_duration_s - 10.0;
  r.convergence_time_s = first < samples.size() ? samples[first].t_s : o.test_duration_s;
  double e2 = 0.0, c2 = 0.0;
  r.cadence_true_rpm_min = 1e9;
  r.cadence_true_rpm_max = -1e9;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (samples[i].t_s < 8.0) continue;  // after the start-up (and Test B's assisted start)
    r.cadence_true_rpm_min = std::min(r.cadence_true_rpm_min, samples[i].true_cadence_rpm);
    r.cadence_true_rpm_max = std::max(r.cadence_true_rpm_max, samples[i].true_cadence_rpm);
  }
  for (std::size_t i = first; i < samples.size(); ++i) {
    r.angle_error_deg_max_after_convergence = std::max(r.angle_error_deg_max_after_convergence, std::abs(samples[i].error_deg));
    e2 += samples[i].error_deg * samples[i].error_deg;
    c2 += samples[i].cadence_error_rpm * samples[i].cadence_error_rpm;
  }
  const double n = static_cast<double>(std::max<std::size_t>(1, samples.size() - first));
  r.angle_error_deg_rms_after_convergence = std::sqrt(e2 / n);
  r.cadence_error_rpm_rms = std::sqrt(c2 / n);
  r.k_omega_final = mean(k_est_end);
  r.k_omega_true = mean(k_true_end);
  r.k_omega_passive = mean(k_est_passive);
  r.k_omega_passive_true = mean(k_true_passive);
  r.k_omega_active = mean(k_est_active);
  r.k_omega_active_true = mean(k_true_active);
  r.synchronisation_losses = rig.decoder.synchronisation_losses();
  return r;
}

ActiveTorqueEstimate run_active_torque_estimation(const CrankEstimationOptions& o,
                                                  const CrankEstimationObserver& on_sample) {
  // Test P and the stimulated cycling after it, with the absolute sensor (§6.4: the work-
  // rate experiments use configuration 2).
  Rig rig(o, false);
  rig.ergometer.start(0.0, 0.0);
  rig.isokinetic(40.0);
  std::vector<double> phi, moment;
  const int passive_steps = static_cast<int>(std::lround(o.passive_duration_s / kEkfStep_s));
  for (int l = 0; l < passive_steps; ++l) {
    rig.step(0.0);
    rig.report("P", on_sample);
    if (rig.time_s() >= 10.0) {  // after the EKF has converged
      phi.push_back(rig.ekf.angle_deg());
      moment.push_back(rig.ekf.motor_moment_Nm());
    }
  }
  const estimation::PassiveTorqueTable lut = estimation::PassiveTorqueTable::from_passive_trial(phi, moment, o.lut_bins);
  const int active_steps = static_cast<int>(std::lround(o.active_duration_s / kEkfStep_s));
  std::vector<double> est, tru, cycle_est, cycle_tru;
  double revolution_start_deg = rig.ergometer.rider()->revolutions();
  double ce = 0.0, ct = 0.0;
  int cn = 0;
  for (int l = 0; l < active_steps; ++l) {
    rig.step(rig.subject.nominal_pulse_width_us);
    rig.report("P", on_sample, lut.active_torque_Nm(rig.ekf.motor_moment_Nm(), rig.ekf.angle_deg()),
               rig.ergometer.rider_active_torque_Nm());
    if (l * kEkfStep_s >= 5.0) {
      est.push_back(lut.active_torque_Nm(rig.ekf.motor_moment_Nm(), rig.ekf.angle_deg()));
      tru.push_back(rig.ergometer.rider_active_torque_Nm());
      ce += est.back();
      ct += tru.back();
      ++cn;
      // Cycle means (what the work-rate controller of §6.4 uses), per true revolution.
      if (rig.ergometer.rider()->revolutions() - revolution_start_deg >= 1.0) {
        cycle_est.push_back(ce / cn);
        cycle_tru.push_back(ct / cn);
        ce = ct = 0.0;
        cn = 0;
        revolution_start_deg += 1.0;
      }
    } else {
      revolution_start_deg = rig.ergometer.rider()->revolutions();
    }
  }
  double cycle_e2 = 0.0, cycle_t = 0.0;
  for (std::size_t i = 0; i < cycle_est.size(); ++i) {
    cycle_e2 += (cycle_est[i] - cycle_tru[i]) * (cycle_est[i] - cycle_tru[i]);
    cycle_t += cycle_tru[i];
  }
  ActiveTorqueEstimate r;
  r.lut_bins = lut.bins();
  r.passive_torque_min_Nm = *std::min_element(lut.values().begin(), lut.values().end());
  r.passive_torque_max_Nm = *std::max_element(lut.values().begin(), lut.values().end());
  const double me = mean(est), mt = mean(tru);
  double e2 = 0.0, t2 = 0.0, see = 0.0, stt = 0.0, set = 0.0;
  for (std::size_t i = 0; i < est.size(); ++i) {
    e2 += (est[i] - tru[i]) * (est[i] - tru[i]);
    t2 += tru[i] * tru[i];
    see += (est[i] - me) * (est[i] - me);
    stt += (tru[i] - mt) * (tru[i] - mt);
    set += (est[i] - me) * (tru[i] - mt);
  }
  const double n = static_cast<double>(std::max<std::size_t>(1, est.size()));
  r.rms_error_Nm = std::sqrt(e2 / n);
  r.rms_true_Nm = std::sqrt(t2 / n);
  r.correlation = see > 0.0 && stt > 0.0 ? set / std::sqrt(see * stt) : 0.0;
  r.cycles = static_cast<int>(cycle_est.size());
  if (r.cycles > 0) {
    r.cycle_mean_error_Nm_rms = std::sqrt(cycle_e2 / r.cycles);
    r.cycle_mean_true_Nm = cycle_t / r.cycles;
  }
  return r;
}

CrankEstimationResult run_crank_estimation(const CrankEstimationOptions& o,
                                           const CrankEstimationObserver& on_sample) {
  CrankEstimationResult r;
  r.subject = o.subject;
  for (const char test : {'A', 'B'})
    for (const bool sector : {true, false})
      r.tests.push_back(run_crank_estimation_test(o, test, sector, on_sample));
  r.active_torque = run_active_torque_estimation(o, on_sample);
  return r;
}

nlohmann::json to_json(const CrankEstimationResult& r) {
  nlohmann::json tests = nlohmann::json::array();
  for (const CrankEstimationTest& t : r.tests) {
    tests.push_back({{"name", t.name},
                     {"sensors", t.sensors},
                     {"converged", t.converged},
                     {"convergence_time_s", t.convergence_time_s},
                     {"angle_error_deg_max_after_convergence", t.angle_error_deg_max_after_convergence},
                     {"angle_error_deg_rms_after_convergence", t.angle_error_deg_rms_after_convergence},
                     {"cadence_error_rpm_rms", t.cadence_error_rpm_rms},
                     {"k_omega_final", t.k_omega_final},
                     {"k_omega_true", t.k_omega_true},
                     {"k_omega_passive", t.k_omega_passive},
                     {"k_omega_passive_true", t.k_omega_passive_true},
                     {"k_omega_active", t.k_omega_active},
                     {"k_omega_active_true", t.k_omega_active_true},
                     {"cadence_true_rpm_min", t.cadence_true_rpm_min},
                     {"cadence_true_rpm_max", t.cadence_true_rpm_max},
                     {"synchronisation_losses", t.synchronisation_losses}});
  }
  const ActiveTorqueEstimate& a = r.active_torque;
  return {{"subject", r.subject},
          {"tests", tests},
          {"active_torque",
           {{"rms_error_Nm", a.rms_error_Nm},
            {"rms_true_Nm", a.rms_true_Nm},
            {"correlation", a.correlation},
            {"cycles", a.cycles},
            {"cycle_mean_error_Nm_rms", a.cycle_mean_error_Nm_rms},
            {"cycle_mean_true_Nm", a.cycle_mean_true_Nm},
            {"lut_bins", a.lut_bins},
            {"passive_torque_min_Nm", a.passive_torque_min_Nm},
            {"passive_torque_max_Nm", a.passive_torque_max_Nm}}}};
}

}  // namespace fesctl::simulation
