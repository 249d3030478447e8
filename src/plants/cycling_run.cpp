#include "fesctl/plants/cycling_run.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include "fesctl/plants/virtual_cyclist.hpp"
#include "fesctl/stim/stimulation_pattern.hpp"

namespace fesctl::plants {
namespace {

double parse_number(const std::string& text, const std::string& entry) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(v)) {
    throw std::invalid_argument("resistance schedule entry '" + entry + "': '" + text + "' is not a number");
  }
  return v;
}

}  // namespace

std::vector<ResistanceStep> parse_resistance_schedule(const std::string& text) {
  std::vector<ResistanceStep> steps;
  std::stringstream items(text);
  std::string entry;
  while (std::getline(items, entry, ',')) {
    const std::size_t colon = entry.find(':');
    ResistanceStep s;
    if (colon == std::string::npos) {
      s.resistance_Nms = parse_number(entry, entry);
    } else {
      s.t_s = parse_number(entry.substr(0, colon), entry);
      s.resistance_Nms = parse_number(entry.substr(colon + 1), entry);
    }
    if (s.resistance_Nms < 0.0) {
      throw std::invalid_argument("resistance schedule entry '" + entry + "': resistance must be >= 0");
    }
    if (!steps.empty() && s.t_s <= steps.back().t_s) {
      throw std::invalid_argument("resistance schedule entry '" + entry + "': times must increase");
    }
    steps.push_back(s);
  }
  if (steps.empty()) throw std::invalid_argument("resistance schedule '" + text + "' is empty");
  return steps;
}

void CyclingRunOptions::validate() const {
  auto bad = [](const char* field, double v, const char* rule) {
    throw std::invalid_argument(std::string("CyclingRunOptions.") + field + " must be " + rule + ", got " +
                                std::to_string(v));
  };
  if (!std::isfinite(duration_s) || duration_s <= 0.0) bad("duration_s", duration_s, "> 0");
  if (duration_s > 48.0 * 3600.0) bad("duration_s", duration_s, "at most 48 h");
  if (!std::isfinite(sample_period_s) || sample_period_s <= 0.0) bad("sample_period_s", sample_period_s, "> 0");
  if (!std::isfinite(start_cadence_rpm)) bad("start_cadence_rpm", start_cadence_rpm, "finite");
  if (!std::isfinite(start_angle_rad)) bad("start_angle_rad", start_angle_rad, "finite");
  for (const ResistanceStep& s : resistance) {
    if (!std::isfinite(s.t_s) || !std::isfinite(s.resistance_Nms) || s.resistance_Nms < 0.0) {
      bad("resistance", s.resistance_Nms, "finite and >= 0");
    }
  }
}

CyclingRecord simulate_cycling(const VirtualSubject& subject, const CyclingRunOptions& o,
                               const std::function<double(std::size_t)>& pulse_width_us) {
  o.validate();
  VirtualCyclist cyclist(subject.cyclist, o.seed);
  stim::StimulationPattern pattern(subject.pattern);
  const double decision_s = subject.pattern.decision_period_s;
  const double ratio = o.sample_period_s / decision_s;
  const long decisions = std::lround(ratio);
  if (decisions < 1 || std::abs(ratio - static_cast<double>(decisions)) > 1e-9 * ratio) {
    throw std::invalid_argument("sample period " + std::to_string(o.sample_period_s) +
                                " s is not a whole number of pattern decision periods (" +
                                std::to_string(decision_s) + " s)");
  }
  cyclist.start(o.start_angle_rad, o.start_cadence_rpm);
  const std::size_t n = static_cast<std::size_t>(std::llround(o.duration_s / o.sample_period_s));
  CyclingRecord r;
  for (auto* v : {&r.t_s, &r.crank_angle_rad, &r.cadence_rpm, &r.true_cadence_rpm, &r.pulse_width_us,
                  &r.resistance_Nms, &r.active_torque_Nm, &r.trainer_power_W}) {
    v->reserve(n);
  }
  std::array<devices::ChannelPulse, devices::kMaxStimChannels> pulses{};
  std::size_t next_step = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * o.sample_period_s;
    while (next_step < o.resistance.size() && o.resistance[next_step].t_s <= t + 1e-9) {
      cyclist.set_resistance(o.resistance[next_step++].resistance_Nms);
    }
    const double width = pulse_width_us(k);
    r.t_s.push_back(t);
    r.crank_angle_rad.push_back(cyclist.crank_angle_rad());
    r.cadence_rpm.push_back(cyclist.cadence_rpm());
    r.true_cadence_rpm.push_back(cyclist.true_cadence_rpm());
    r.pulse_width_us.push_back(width);
    r.resistance_Nms.push_back(cyclist.resistance());
    r.active_torque_Nm.push_back(cyclist.active_torque_Nm());
    r.trainer_power_W.push_back(cyclist.trainer_power_W());
    for (long j = 0; j < decisions; ++j) {
      pattern.decide(cyclist.crank_angle_rad(), cyclist.cadence_rpm(), width, pulses);
      cyclist.advance(decision_s, pulses);
    }
  }
  return r;
}

void write_cycling_csv(const CyclingRecord& r, std::ostream& out) {
  out << "t_s,crank_angle_rad,cadence_rpm,true_cadence_rpm,pulse_width_us,resistance,active_torque_Nm,"
         "trainer_power_W\n";
  char line[256];
  for (std::size_t k = 0; k < r.size(); ++k) {
    std::snprintf(line, sizeof line, "%.3f,%.6f,%.4f,%.4f,%.3f,%.6g,%.5f,%.5f\n", r.t_s[k], r.crank_angle_rad[k],
                  r.cadence_rpm[k], r.true_cadence_rpm[k], r.pulse_width_us[k], r.resistance_Nms[k],
                  r.active_torque_Nm[k], r.trainer_power_W[k]);
    out << line;
  }
}

}  // namespace fesctl::plants
