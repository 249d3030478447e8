#include "fesctl/sessions/drop_foot/foot_commands.hpp"

#include <stdexcept>
#include <utility>

namespace fesctl::sessions {

IlcStrideCommand::IlcStrideCommand(std::vector<double> toe_contact_curve, double full_scale_us)
    : contact_(std::move(toe_contact_curve)), full_scale_us_(full_scale_us) {
  if (contact_.empty()) throw std::invalid_argument("IlcStrideCommand: empty toe-contact curve");
  measured_.resize(contact_.size());
}

void IlcStrideCommand::prepare(std::span<const double> profile, int stance_samples,
                               int phase_lead) noexcept {
  profile_ = profile;
  stance_ = stance_samples;
  phi_ = phase_lead;
  count_ = 0;
  k_ = 0;
  touched_ = false;
}

double IlcStrideCommand::pulse_width_us(const runtime::CommandInputs& in) noexcept {
  const int n = static_cast<int>(contact_.size());
  const int m = k_ - stance_;  // y(m) was measured in the period before this tick
  if (m >= 1 && m <= n && !touched_) {
    const double y = in.angle_rad;
    measured_[count_++] = y;
    if (y < contact_[static_cast<std::size_t>(m - 1)]) touched_ = true;
  }
  double u = 0.0;
  const int i = k_ - (stance_ - phi_);  // index into the profile window
  if (i >= 0 && m < n && !touched_ && !profile_.empty()) {
    u = i < static_cast<int>(profile_.size()) ? profile_[static_cast<std::size_t>(i)] : profile_.back();
  }
  ++k_;
  return u * full_scale_us_;
}

RecordedSequenceCommand::RecordedSequenceCommand(std::size_t capacity, double full_scale_us)
    : u_(capacity), y_(capacity), full_scale_us_(full_scale_us) {}

void RecordedSequenceCommand::prepare(std::span<const double> u) noexcept {
  sequence_ = u.size() <= u_.size() ? u : u.first(u_.size());
  count_ = 0;
  k_ = 0;
}

double RecordedSequenceCommand::pulse_width_us(const runtime::CommandInputs& in) noexcept {
  if (k_ >= 1 && k_ <= sequence_.size()) {  // the pitch after period k - 1
    u_[count_] = sequence_[k_ - 1];
    y_[count_] = in.angle_rad;
    ++count_;
  }
  const double u = k_ < sequence_.size() ? sequence_[k_] : 0.0;
  ++k_;
  return u * full_scale_us_;
}

}  // namespace fesctl::sessions
