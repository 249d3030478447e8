#include "fesctl/plants/knee_model.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Dense>

#include "fesctl/plants/muscle_dynamics.hpp"

namespace fesctl::plants {
namespace {

/// Smooth threshold w ln(1 + e^(x/w)) and its inverse.
double softplus(double x, double w) noexcept {
  const double z = x / w;
  return z > 30.0 ? x : w * std::log1p(std::exp(z));
}
double softplus_inverse(double y, double w) {
  const double z = y / w;
  return z > 30.0 ? y : w * std::log(std::expm1(z));
}

double moment_angle_factor(const KneeParameters& p, double angle) noexcept {
  const double x = (angle - p.optimal_angle) / p.moment_angle_width;
  return std::exp(-x * x);
}

double stiffening(const KneeParameters& p, double phi) noexcept {
  return std::exp(p.passive_exponent_per_rad * (phi - p.full_extension_rad));
}

/// Gravity, passive elastic and end-stop moment opposing extension at phi (N m).
double static_load_Nm(const KneeParameters& p, double phi) noexcept {
  const double elastic = p.elastic_moment_Nm * (stiffening(p, phi) - stiffening(p, 0.0));
  const double stop = phi > p.full_extension_rad
                          ? p.end_stop_stiffness_Nm_per_rad * (phi - p.full_extension_rad) : 0.0;
  return p.gravity_moment_Nm * std::sin(phi) + elastic + stop;
}

/// phi'' at (phi, w) with activation a, fitness f, external moment held.
double acceleration(const KneeParameters& p, double phi, double w, double a, double f,
                    double external_Nm) noexcept {
  const double fv = std::clamp(1.0 - w / p.max_shortening_velocity_rad_s, 0.0, p.max_lengthening_factor);
  const double muscle = p.max_moment_Nm * f * a * moment_angle_factor(p, phi / p.full_extension_rad) * fv;
  const double viscous = (p.viscous_Nms + p.extension_viscous_Nms * stiffening(p, phi)) * w;
  return (muscle + external_Nm - static_load_Nm(p, phi) - viscous) / p.inertia_kgm2;
}

/// Faddeev-LeVerrier: det(zI - M) = z^n + c_1 z^(n-1) + ... + c_n, returned as [1, c_1..c_n].
std::vector<double> characteristic_polynomial(const Eigen::MatrixXd& M) {
  const Eigen::Index n = M.rows();
  std::vector<double> c(static_cast<std::size_t>(n) + 1, 0.0);
  c[0] = 1.0;
  Eigen::MatrixXd Mk = Eigen::MatrixXd::Zero(n, n);
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  for (Eigen::Index k = 1; k <= n; ++k) {
    Mk = M * Mk + c[static_cast<std::size_t>(k - 1)] * I;
    c[static_cast<std::size_t>(k)] = -(M * Mk).trace() / static_cast<double>(k);
  }
  return c;
}

}  // namespace

double knee_recruitment(const KneeParameters& p, double pulse_width_us) noexcept {
  if (!(pulse_width_us > 0.0)) return 0.0;
  const double charge_nC = p.current_mA * pulse_width_us;
  return 1.0 - std::exp(-softplus(charge_nC - p.threshold_charge_nC, p.toe_charge_nC) /
                        p.saturation_charge_nC);
}

double knee_static_moment_Nm(const KneeParameters& p, double angle, double recruitment,
                             double fitness) noexcept {
  const double phi = angle * p.full_extension_rad;
  return p.max_moment_Nm * fitness * recruitment * moment_angle_factor(p, angle) - static_load_Nm(p, phi);
}

double knee_static_angle(const KneeParameters& p, double pulse_width_us, double fitness) {
  const double r = knee_recruitment(p, std::clamp(pulse_width_us, 0.0, p.max_pulse_width_us));
  // The stable equilibrium is the first downward crossing of the net moment from Theta = 0.
  const double dtheta = 1e-3;
  double lo = 0.0;
  if (knee_static_moment_Nm(p, lo, r, fitness) <= 0.0) return 0.0;
  for (int i = 1; i <= 2000; ++i) {
    double hi = i * dtheta;
    if (knee_static_moment_Nm(p, hi, r, fitness) < 0.0) {
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        (knee_static_moment_Nm(p, mid, r, fitness) > 0.0 ? lo : hi) = mid;
      }
      return 0.5 * (lo + hi);
    }
    lo = hi;
  }
  throw std::runtime_error("knee_static_angle: no equilibrium below Theta = 2");
}

double knee_equilibrium_pulse_width_us(const KneeParameters& p, double angle, double fitness) {
  if (!(std::isfinite(angle) && angle >= 0.0)) {
    std::ostringstream os;
    os << "knee equilibrium: angle = " << angle << ": must be a number >= 0";
    throw std::invalid_argument(os.str());
  }
  if (angle == 0.0) return 0.0;
  const double phi = angle * p.full_extension_rad;
  const double r = static_load_Nm(p, phi) / (p.max_moment_Nm * fitness * moment_angle_factor(p, angle));
  if (!(r < 1.0)) {
    std::ostringstream os;
    os << "knee equilibrium: angle = " << angle << ": needs recruitment " << r << " >= 1";
    throw std::invalid_argument(os.str());
  }
  const double charge_nC = p.threshold_charge_nC +
                           softplus_inverse(-p.saturation_charge_nC * std::log1p(-r), p.toe_charge_nC);
  const double pw = charge_nC / p.current_mA;
  if (pw > p.max_pulse_width_us) {
    std::ostringstream os;
    os << "knee equilibrium: angle = " << angle << ": needs pulse width " << pw << " us > "
       << p.max_pulse_width_us << " us";
    throw std::invalid_argument(os.str());
  }
  return pw;
}

std::vector<double> knee_static_curve(const KneeParameters& p, const std::vector<double>& pulse_width_us) {
  std::vector<double> out;
  out.reserve(pulse_width_us.size());
  for (double pw : pulse_width_us) out.push_back(knee_static_angle(p, pw));
  return out;
}

void advance_knee_sample(const KneeParameters& p, KneeState& s, double recruitment,
                         double external_moment_Nm) noexcept {
  const double h = p.integration_step_s;
  const int steps = static_cast<int>(std::lround(p.Ts_s / h));
  const int delay_steps = static_cast<int>(std::lround(p.contraction_delay_s / h));
  const double rise = first_order_factor(h, p.activation_time_constant_s);
  const double fall = first_order_factor(h, p.relaxation_time_constant_s);
  const bool fatigue = p.fatigue_time_constant_s > 0.0;
  double phi = s.extension_rad, w = s.velocity_rad_s, a = s.activation, f = s.fitness;
  for (int i = 0; i < steps; ++i) {
    // The previous sample's last pulse excites for the contraction delay, then this sample's.
    const double e = i < delay_steps ? s.previous_recruitment : recruitment;
    const double a1 = acceleration(p, phi, w, a, f, external_moment_Nm);
    const double w1 = w;
    const double a2 = acceleration(p, phi + 0.5 * h * w1, w + 0.5 * h * a1, a, f, external_moment_Nm);
    const double w2 = w + 0.5 * h * a1;
    const double a3 = acceleration(p, phi + 0.5 * h * w2, w + 0.5 * h * a2, a, f, external_moment_Nm);
    const double w3 = w + 0.5 * h * a2;
    const double a4 = acceleration(p, phi + h * w3, w + h * a3, a, f, external_moment_Nm);
    const double w4 = w + h * a3;
    phi += h / 6.0 * (w1 + 2.0 * w2 + 2.0 * w3 + w4);
    w += h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
    if (fatigue) {
      f += h * fitness_rate(f, a, p.fatigue_time_constant_s, p.recovery_time_constant_s, p.min_fitness);
    }
    a = activation_update(a, e, rise, fall);
  }
  s = {phi, w, a, recruitment, f};
}

KneeLinearisation linearise_knee(const KneeParameters& p, double angle) {
  p.validate();
  KneeParameters q = p;
  q.fatigue_time_constant_s = 0.0;  // the fitness is held at 1
  const double pw0 = knee_equilibrium_pulse_width_us(q, angle);
  const double r0 = knee_recruitment(q, pw0);
  const KneeState x0{angle * q.full_extension_rad, 0.0, r0, r0, 1.0};
  auto map = [&](const Eigen::Vector4d& x, double pw) {
    KneeState s{x(0), x(1), x(2), x(3), 1.0};
    advance_knee_sample(q, s, knee_recruitment(q, pw), 0.0);
    return Eigen::Vector4d(s.extension_rad, s.velocity_rad_s, s.activation, s.previous_recruitment);
  };
  const Eigen::Vector4d x(x0.extension_rad, x0.velocity_rad_s, x0.activation, x0.previous_recruitment);
  const Eigen::Vector4d dx(1e-6, 1e-6, 1e-7, 1e-7);
  Eigen::Matrix4d Ad;
  for (int j = 0; j < 4; ++j) {
    Eigen::Vector4d e = Eigen::Vector4d::Zero();
    e(j) = dx(j);
    Ad.col(j) = (map(x + e, pw0) - map(x - e, pw0)) / (2.0 * dx(j));
  }
  const double du = 1e-3;
  const Eigen::Vector4d Bd = (map(x, pw0 + du) - map(x, pw0 - du)) / (2.0 * du);
  Eigen::RowVector4d C = Eigen::RowVector4d::Zero();
  C(0) = 1.0 / q.full_extension_rad;
  // SISO: C adj(zI - A) B = det(zI - A + B C) - det(zI - A) (matrix determinant lemma).
  const std::vector<double> den = characteristic_polynomial(Ad);
  const std::vector<double> with_feedback = characteristic_polynomial(Ad - Bd * C);
  std::vector<double> num(den.size());
  for (std::size_t i = 0; i < den.size(); ++i) num[i] = with_feedback[i] - den[i];
  double scale = 0.0;
  for (double v : num) scale = std::max(scale, std::abs(v));
  std::size_t first = 0;
  while (first < num.size() && std::abs(num[first]) <= 1e-9 * scale) ++first;
  std::vector<double> B(num.begin() + static_cast<std::ptrdiff_t>(first), num.end());
  while (B.size() > 1 && std::abs(B.back()) <= 1e-9 * scale) B.pop_back();
  std::vector<double> A = den;
  while (A.size() > 1 && std::abs(A.back()) <= 1e-12) A.pop_back();

  KneeLinearisation lin{angle, pw0,
                        model::TransferFunction(poly::Polynomial(B), poly::Polynomial(A),
                                                static_cast<int>(first), q.Ts_s),
                        {}, 0.0, 0.0};
  std::vector<std::complex<double>> poles = lin.plant.poles();
  std::sort(poles.begin(), poles.end(), [](auto l, auto r) { return std::abs(l) > std::abs(r); });
  if (poles.size() >= 2) {
    lin.dominant_poles = {poles[0], poles[1]};
    if (lin.dominant_poles[0].imag() < lin.dominant_poles[1].imag()) {
      std::swap(lin.dominant_poles[0], lin.dominant_poles[1]);
    }
    const std::complex<double> s = std::log(lin.dominant_poles[0]) / q.Ts_s;
    lin.natural_frequency_rad_s = std::abs(s);
    lin.damping_ratio = -s.real() / std::abs(s);
  }
  return lin;
}

VirtualKnee::VirtualKnee(KneeParameters parameters, std::uint64_t seed)
    : p_(std::move(parameters)), random_(seed) {
  p_.validate();
}

double VirtualKnee::step(double pulse_width_us, double external_moment_Nm) noexcept {
  double pw = std::isfinite(pulse_width_us) ? pulse_width_us : 0.0;
  if (pw < 0.0 || pw > p_.max_pulse_width_us) ++saturated_samples_;
  pw = std::clamp(pw, 0.0, p_.max_pulse_width_us);
  applied_pw_ = pw;
  const double m_ext = std::isfinite(external_moment_Nm) ? external_moment_Nm : 0.0;
  advance_knee_sample(p_, s_, knee_recruitment(p_, pw), m_ext);
  time_s_ += p_.Ts_s;
  measured_ = angle() + (p_.angle_noise_std > 0.0 ? p_.angle_noise_std * random_.normal() : 0.0);
  return measured_;
}

void VirtualKnee::settle_at(double pulse_width_us) {
  const double pw = std::clamp(pulse_width_us, 0.0, p_.max_pulse_width_us);
  const double r = knee_recruitment(p_, pw);
  s_.extension_rad = knee_static_angle(p_, pw, s_.fitness) * p_.full_extension_rad;
  s_.velocity_rad_s = 0.0;
  s_.activation = r;
  s_.previous_recruitment = r;
  applied_pw_ = pw;
  measured_ = angle();
}

}  // namespace fesctl::plants
