#pragma once
// What isometric pattern finding makes of the forces (thesis §4.4.3, seed 000 §2.2):
//  - the static interval of a muscle is the longest run of measured crank angles inside
//    its geometric interval (Table 4.3) whose tangential force is worthwhile (at least a
//    fraction of the muscle's largest) and whose co-activation is small (the opposing
//    share at most a fraction of the positive share), widened by half a grid step at both
//    ends;
//  - the currents even out the sides: per muscle group, both sides are given the force of
//    the weaker side at its test current, on the force-current line through the two
//    measurements at the best angle, F(I) = s (I - I_0) (linear recruitment above
//    threshold, plants/virtual_cyclist.hpp).
// Design code: allocates, throws std::invalid_argument naming the bad input.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace fesctl::sessions {

/// One isometric measurement: the force above the rest reading at one crank angle.
struct IsometricPoint {
  double angle_deg = 0.0;
  double force_N = 0.0;       ///< stimulated minus rest tangential force
  double opposing_N = 0.0;    ///< co-activation share (NaN when the device cannot tell)
  double coactivation = 0.0;  ///< opposing / (force + opposing); NaN when unknown
  bool kept = false;          ///< worthwhile force and little co-activation
  nlohmann::json to_json() const;
};

/// The kept sub-interval of one muscle.
struct KeptInterval {
  bool found = false;                      ///< false: no angle qualified, the muscle is left out
  double start_deg = 0.0, stop_deg = 0.0;  ///< in [0, 360), cycling direction
  std::size_t first = 0, last = 0;         ///< indices of the run's first and last point
  double peak_force_N = 0.0;
  std::size_t peak_index = 0;
};

/// Marks points[i].kept and returns the longest run of kept points (ties: the one holding
/// the peak, then the first); the interval covers the run's grid cells (+- step / 2).
/// Points must be in cycling order along one interval. Throws when empty or step <= 0.
KeptInterval keep_sub_interval(std::vector<IsometricPoint>& points, double step_deg,
                               double min_force_fraction, double max_coactivation);

/// The force-current line through two measurements at one angle.
struct ForceCurrentLine {
  double slope_N_per_mA = 0.0;
  double threshold_mA = 0.0;  ///< I_0: where the line crosses zero force
  bool valid = false;         ///< slope > 0 (more current, more force)
};
ForceCurrentLine force_current_line(double current_a_mA, double force_a_N, double current_b_mA,
                                    double force_b_N);
/// The current that gives `force_N` on the line, I_0 + F / s, limited to [0, max_mA];
/// nullopt when the line is not valid.
std::optional<double> current_for_force(const ForceCurrentLine& line, double force_N, double max_mA);

/// Crank-angle span from start to stop in the cycling direction, in (0, 360].
double span_deg(double start_deg, double stop_deg);
double wrap_deg(double angle_deg);

}  // namespace fesctl::sessions
