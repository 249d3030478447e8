#pragma once
// Metrics of recorded signals (offline, numerical; the sessions evaluate their trials
// with them):
//
//  * rise time: 10 %-90 % of a step (MATLAB stepinfo's definition; the rise-time
//    specification (2.55)-(2.56), omega_0 = 3.2/t_r, gives a critically damped reference
//    model whose 10-90 % rise time is 3.36/omega_0 = 1.05 t_r);
//  * harmonics in a phase angle: a signal whose periodic part is periodic in a measured
//    angle theta (e.g. a crank angle, thesis §4.6.2) has its h-th harmonic fitted by least
//    squares as  y = c0 + c1 t + a cos(h theta) + b sin(h theta)  (the trend absorbs
//    drift), amplitude sqrt(a^2 + b^2). Fitting against the measured angle rather than a
//    fixed frequency keeps the estimate right when the angular speed wanders;
//  * RMS difference of two signals; centred moving average.
#include <span>
#include <vector>

namespace fesctl::model {

/// Centred moving average of odd length n (shrinks at the ends). n = 1 copies.
std::vector<double> centred_moving_average(std::span<const double> y, int n);

/// y with its angle-periodic part removed without smoothing the slow part: the first
/// `harmonics` angle harmonics of y - MA(y) (MA over `window` samples, about one
/// revolution) are fitted by least squares over the whole record -- leaving out samples
/// where the slow part changes by more than transient_change within one window (steps) --
/// and subtracted. Unlike a moving average this does not stretch a step, so rise times
/// stay unbiased.
std::vector<double> remove_angle_harmonics(std::span<const double> angle_rad, std::span<const double> y,
                                           int window, int harmonics = 2, double transient_change = 1.0);

/// 10-90 % rise time of y after a step at t_step_s from level y0 to y1, searched until
/// t_end_s; NaN when the 90 % level is not reached, or when y is already past the 10 %
/// level at the step (it never settled at y0).
double rise_time_10_90(std::span<const double> t_s, std::span<const double> y, double t_step_s,
                       double y0, double y1, double t_end_s);

/// Amplitude of the h-th angle harmonic of y over samples [first, last) (see above): fits
/// cos(h theta), sin(h theta) with a constant and a linear trend. Throws std::invalid_argument when the window has fewer than 8
/// samples or h < 1.
double angle_harmonic_amplitude(std::span<const double> t_s, std::span<const double> angle_rad,
                                std::span<const double> y, std::size_t first, std::size_t last,
                                int harmonic = 1);

/// RMS of a - b over [first, last).
double rms_difference(std::span<const double> a, std::span<const double> b, std::size_t first,
                      std::size_t last);

/// Index of the first sample with t >= t_s (size() if none).
std::size_t index_at(std::span<const double> t_s, double t);

}  // namespace fesctl::model
