#pragma once
// Crank-angle detection from a coded disk with six sectors of unequal size (thesis §5.4.2,
// Fig. 5.11). The device reports only "entered a white/black sector" events (polled every
// 10 ms). At nearly constant speed the time spent in a sector is proportional to its size,
// so the last few dwell times, normalised by their sum, identify which sectors they were;
// from then on every event is the crossing of a known border and yields an angle
// measurement for the crank EKF (delta2 in (5.21)). Once identified the disk works as an
// incremental sensor with unequal increments and constant speed is no longer needed.
//
// Geometry: sector i spans [border_i, border_{i+1}) with border_0 = first_border_deg and
// border_i = border_0 + sum_{j<i} size_j; sector 0 is white when first_sector_white, the
// colours alternate. The direction of travel comes from the sign of the cadence
// measurement: forward (+1) entering sector i crosses border_i, backward (-1) entering
// sector i crosses border_{i+1}. A reversal inside a sector re-crosses the border it came
// through, which the same rule handles.
//
// Synchronisation is lost (and identification restarts) when a colour repeats (an event
// was missed) or, at unchanged direction, a dwell ratio departs from the expected sector
// ratio by more than resync_ratio_factor.
//
// Default sizes: the text of the thesis does not carry Fig. 5.11's numbers; the defaults
// are our choice of six distinct sizes that three consecutive dwells identify uniquely
// (checked by the constructor). Every size is configurable.
//
// on_sector_change() allocates and throws nothing.
#include <array>
#include <cstdint>

namespace fesctl::estimation {

inline constexpr int kSectorCount = 6;

struct SectorDiskParameters {
  std::array<double, kSectorCount> sector_sizes_deg{20.0, 40.0, 60.0, 80.0, 70.0, 90.0};
  double first_border_deg = 0.0;
  bool first_sector_white = true;
  /// Identification accepts a candidate when every normalised dwell is within this
  /// relative error of the candidate's normalised size (and no other candidate is).
  double identification_tolerance = 0.18;
  /// Dwells compared at identification (2..kSectorCount).
  int identification_dwells = 3;
  double resync_ratio_factor = 2.0;
  /// Throws std::invalid_argument naming the field: sizes must be positive and sum to
  /// 360 deg, tolerances positive, and the sizes identifiable with the tolerance (every
  /// pair of candidate windows further apart than twice the tolerance).
  void validate() const;
  /// The smallest log-distance between two candidate dwell windows (the margin that
  /// validate() compares with 2 log(1 + tolerance)).
  double identification_margin() const;
  double border_deg(int border) const noexcept;  ///< border_i wrapped into [0, 360)
  bool sector_white(int sector) const noexcept;
};

struct SectorAngle {
  bool valid = false;     ///< an angle measurement is available (EKF delta2 = 1)
  double angle_deg = 0.0; ///< the crossed border, [0, 360)
  int sector = -1;        ///< the sector just entered
};

class SectorDiskDecoder {
 public:
  explicit SectorDiskDecoder(const SectorDiskParameters& parameters);

  /// A sector-change event at t_s: the sensor now sees `white`; direction is the sign of
  /// the measured cadence (+1 forward, -1 backward, 0 unknown: the last known direction is
  /// kept).
  SectorAngle on_sector_change(double t_s, bool white, int direction) noexcept;
  void reset() noexcept;

  bool synchronised() const noexcept { return synchronised_; }
  int current_sector() const noexcept { return sector_; }
  /// Times synchronisation was lost since construction.
  std::uint32_t synchronisation_losses() const noexcept { return losses_; }
  const SectorDiskParameters& parameters() const noexcept { return p_; }

 private:
  bool try_identify(int entered_sector_colour_white) noexcept;
  void lose_synchronisation() noexcept;

  SectorDiskParameters p_;
  std::array<double, kSectorCount> dwell_s_{};  ///< newest first
  int dwell_count_ = 0;
  bool have_event_ = false;
  double last_event_s_ = 0.0;
  bool last_white_ = false;
  int direction_ = 1;
  int last_direction_ = 0;
  bool synchronised_ = false;
  int sector_ = -1;
  std::uint32_t losses_ = 0;
};

}  // namespace fesctl::estimation
