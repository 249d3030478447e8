#include "fesctl/estimation/sector_disk.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace fesctl::estimation {

namespace {

int wrap_sector(int s) noexcept { return ((s % kSectorCount) + kSectorCount) % kSectorCount; }

/// max_k |log(a_k / sum a) - log(b_k / sum b)| over a window of n values.
template <typename A, typename B>
double window_distance(const A& a, const B& b, int n) noexcept {
  double sa = 0.0, sb = 0.0;
  for (int k = 0; k < n; ++k) {
    sa += a[k];
    sb += b[k];
  }
  double d = 0.0;
  for (int k = 0; k < n; ++k) d = std::max(d, std::abs(std::log(a[k] / sa) - std::log(b[k] / sb)));
  return d;
}

/// Sizes of the n sectors dwelled in before entering `entered` in `direction`, newest first.
std::array<double, kSectorCount> window_sizes(const SectorDiskParameters& p, int entered, int direction, int n) {
  std::array<double, kSectorCount> w{};
  for (int k = 0; k < n; ++k) w[static_cast<std::size_t>(k)] = p.sector_sizes_deg[static_cast<std::size_t>(
      wrap_sector(entered - direction * (k + 1)))];
  return w;
}

}  // namespace

double SectorDiskParameters::border_deg(int border) const noexcept {
  double a = first_border_deg;
  for (int j = 0; j < wrap_sector(border); ++j) a += sector_sizes_deg[static_cast<std::size_t>(j)];
  a = std::fmod(a, 360.0);
  return a < 0.0 ? a + 360.0 : a;
}

bool SectorDiskParameters::sector_white(int sector) const noexcept {
  return (wrap_sector(sector) % 2 == 0) == first_sector_white;
}

double SectorDiskParameters::identification_margin() const {
  const int n = identification_dwells;
  double margin = std::numeric_limits<double>::infinity();
  for (const int direction : {1, -1})
    for (int a = 0; a < kSectorCount; ++a)
      for (int b = 0; b < kSectorCount; ++b) {
        if (a == b || (a % 2) != (b % 2)) continue;  // the entered colour tells them apart
        margin = std::min(margin, window_distance(window_sizes(*this, a, direction, n),
                                                  window_sizes(*this, b, direction, n), n));
      }
  return margin;
}

void SectorDiskParameters::validate() const {
  double sum = 0.0;
  for (std::size_t i = 0; i < sector_sizes_deg.size(); ++i) {
    if (!(sector_sizes_deg[i] > 0.0) || !std::isfinite(sector_sizes_deg[i]))
      throw std::invalid_argument("sector disk: sector_sizes_deg[" + std::to_string(i) +
                                  "] = " + std::to_string(sector_sizes_deg[i]) + " must be > 0");
    sum += sector_sizes_deg[i];
  }
  if (std::abs(sum - 360.0) > 1e-9)
    throw std::invalid_argument("sector disk: sector_sizes_deg sum to " + std::to_string(sum) + ", not 360");
  if (!std::isfinite(first_border_deg))
    throw std::invalid_argument("sector disk: first_border_deg must be finite");
  if (!(identification_tolerance > 0.0) || !(identification_tolerance < 1.0))
    throw std::invalid_argument("sector disk: identification_tolerance = " +
                                std::to_string(identification_tolerance) + " must be in (0, 1)");
  if (identification_dwells < 2 || identification_dwells > kSectorCount)
    throw std::invalid_argument("sector disk: identification_dwells = " + std::to_string(identification_dwells) +
                                " must be in 2..6");
  if (!(resync_ratio_factor > 1.0))
    throw std::invalid_argument("sector disk: resync_ratio_factor = " + std::to_string(resync_ratio_factor) +
                                " must be > 1");
  const double margin = identification_margin();
  if (!(margin > 2.0 * std::log1p(identification_tolerance)))
    throw std::invalid_argument("sector disk: sector_sizes_deg cannot be told apart from " +
                                std::to_string(identification_dwells) + " dwells with identification_tolerance " +
                                std::to_string(identification_tolerance) + " (margin " + std::to_string(margin) +
                                ")");
}

SectorDiskDecoder::SectorDiskDecoder(const SectorDiskParameters& parameters)
    : p_((parameters.validate(), parameters)) {}

void SectorDiskDecoder::reset() noexcept {
  dwell_count_ = 0;
  have_event_ = false;
  last_direction_ = 0;
  synchronised_ = false;
  sector_ = -1;
}

void SectorDiskDecoder::lose_synchronisation() noexcept {
  if (synchronised_) ++losses_;
  synchronised_ = false;
  sector_ = -1;
  dwell_count_ = 0;
}

bool SectorDiskDecoder::try_identify(int entered_white) noexcept {
  const int n = p_.identification_dwells;
  if (dwell_count_ < n) return false;
  const double accept = std::log1p(p_.identification_tolerance);
  int best = -1, within = 0;
  double best_distance = std::numeric_limits<double>::infinity();
  for (int s = 0; s < kSectorCount; ++s) {
    if (p_.sector_white(s) != (entered_white != 0)) continue;
    const double d = window_distance(dwell_s_, window_sizes(p_, s, direction_, n), n);
    if (d < accept) ++within;
    if (d < best_distance) {
      best_distance = d;
      best = s;
    }
  }
  if (within != 1) return false;
  synchronised_ = true;
  sector_ = best;
  return true;
}

SectorAngle SectorDiskDecoder::on_sector_change(double t_s, bool white, int direction) noexcept {
  if (direction != 0) direction_ = direction > 0 ? 1 : -1;
  SectorAngle out;
  if (!std::isfinite(t_s)) return out;
  if (have_event_ && white == last_white_) {
    // The colour did not change: an event was lost, the position is unknown.
    lose_synchronisation();
    last_event_s_ = t_s;
    last_direction_ = direction_;
    return out;
  }
  const bool reversed = have_event_ && last_direction_ != 0 && last_direction_ != direction_;
  if (reversed) dwell_count_ = 0;  // a dwell ending in a reversal says nothing about size
  if (have_event_ && !reversed) {
    const double dwell = t_s - last_event_s_;
    if (dwell > 0.0) {
      std::rotate(dwell_s_.rbegin(), dwell_s_.rbegin() + 1, dwell_s_.rend());
      dwell_s_[0] = dwell;
      dwell_count_ = std::min(dwell_count_ + 1, kSectorCount);
    }
  }
  have_event_ = true;
  last_event_s_ = t_s;
  last_white_ = white;
  last_direction_ = direction_;

  if (synchronised_) {
    const int entered = wrap_sector(sector_ + direction_);
    if (p_.sector_white(entered) != white) {
      lose_synchronisation();
      return out;
    }
    if (!reversed && dwell_count_ >= 2) {
      // Consecutive dwells at unchanged direction: their ratio follows the sizes.
      const double expected = p_.sector_sizes_deg[static_cast<std::size_t>(sector_)] /
                              p_.sector_sizes_deg[static_cast<std::size_t>(wrap_sector(sector_ - direction_))];
      const double measured = dwell_s_[0] / dwell_s_[1];
      const double factor = measured > expected ? measured / expected : expected / measured;
      if (factor > p_.resync_ratio_factor) {
        lose_synchronisation();
        return out;
      }
    }
    sector_ = entered;
  } else if (reversed || !try_identify(white ? 1 : 0)) {
    return out;
  }
  out.valid = true;
  out.sector = sector_;
  out.angle_deg = p_.border_deg(direction_ > 0 ? sector_ : sector_ + 1);
  return out;
}

}  // namespace fesctl::estimation
