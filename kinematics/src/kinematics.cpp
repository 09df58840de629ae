// The prescribed motions and the Fourier projection of sampled periodic signals
// (dynstab/kinematics.hpp; paper Eqs. 3.1–3.2, 3.10–3.11, 3.14–3.15).
#include "dynstab/kinematics.hpp"

#include <cmath>
#include <numbers>

#include "dynstab/errors.hpp"

namespace dynstab::kinematics {

std::string_view motion_type_name(MotionType type) {
  switch (type) {
    case MotionType::harmonic_pitch: return "harmonic_pitch";
    case MotionType::constant_pitch_rate: return "constant_pitch_rate";
    case MotionType::constant_roll_rate: return "constant_roll_rate";
  }
  return "?";
}

double AngleSchedule::value(double t) const { return offset + rate * (t - t0) + amplitude * std::sin(phase(t)); }

double AngleSchedule::derivative(double t) const { return rate + amplitude * omega * std::cos(phase(t)); }

BodyRates body_rates(double phi, double alpha_dot, double phi_dot) {
  return {phi_dot, alpha_dot * std::cos(phi), -(alpha_dot * std::sin(phi))};
}

ReducedRates reduced_rates(const BodyRates& w, double speed) {
  return {reduced_of_rate(w.p, speed), reduced_of_rate(w.q, speed), reduced_of_rate(w.r, speed)};
}

MotionState PrescribedMotion::at(double t) const {
  MotionState s;
  s.t = t;
  s.alpha = pitch.value(t);
  s.phi = roll.value(t);
  s.alpha_dot = pitch.derivative(t);
  s.phi_dot = roll.derivative(t);
  s.rates = body_rates(s.phi, s.alpha_dot, s.phi_dot);
  s.reduced = reduced_rates(s.rates, speed);
  return s;
}

MotionType PrescribedMotion::type() const {
  if (pitch.amplitude != 0.0 && pitch.omega != 0.0) return MotionType::harmonic_pitch;
  if (pitch.rate != 0.0) return MotionType::constant_pitch_rate;
  return MotionType::constant_roll_rate;
}

PrescribedMotion harmonic_pitch(double alpha0, double amplitude, double reduced_frequency, double periods,
                                double speed, double phi0, double roll_rate_star) {
  const double omega = rate_of_reduced(reduced_frequency, speed);  // Eq. 3.2
  PrescribedMotion m;
  m.pitch = {alpha0, 0.0, amplitude, omega};
  m.roll = {phi0, rate_of_reduced(roll_rate_star, speed), 0.0, 0.0};
  m.speed = speed;
  m.duration = periods * 2.0 * std::numbers::pi / omega;
  return m;
}

PrescribedMotion constant_pitch_rate(double alpha_start, double travel, double pitch_rate_star, double speed,
                                     double phi) {
  const double q = rate_of_reduced(pitch_rate_star, speed);  // Eq. 3.11
  PrescribedMotion m;
  m.pitch = {alpha_start, q, 0.0, 0.0};
  m.roll = {phi, 0.0, 0.0, 0.0};
  m.speed = speed;
  m.duration = travel / q;  // Eq. 3.10: Δα = q Δt
  return m;
}

PrescribedMotion constant_roll_rate(double alpha, double phi_start, double roll_angle, double roll_rate_star,
                                    double speed) {
  const double p = rate_of_reduced(roll_rate_star, speed);  // Eq. 3.15
  PrescribedMotion m;
  m.pitch = {alpha, 0.0, 0.0, 0.0};
  m.roll = {phi_start, p, 0.0, 0.0};
  m.speed = speed;
  m.duration = roll_angle / std::abs(p);
  return m;
}

double period_of(double omega) { return 2.0 * std::numbers::pi / std::abs(omega); }

FirstHarmonic first_harmonic(std::span<const double> y) {
  FirstHarmonic h;
  const std::size_t n = y.size();
  if (n < 3) throw InputError("kinematics: the first harmonic needs at least 3 samples");
  for (std::size_t i = 0; i < n; ++i) {
    const double wt = 2.0 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
    h.mean += y[i] / static_cast<double>(n);
    h.in_phase += 2.0 * y[i] * std::sin(wt) / static_cast<double>(n);
    h.out_of_phase += 2.0 * y[i] * std::cos(wt) / static_cast<double>(n);
  }
  return h;
}

double trigonometric_interpolant(std::span<const double> c, double phase) {
  const int n = static_cast<int>(c.size());
  const int k_max = (n - 1) / 2;
  double v = 0.0;
  for (int i = 0; i < n; ++i) v += c[static_cast<std::size_t>(i)];
  v /= n;
  for (int j = 1; j <= k_max; ++j) {
    double a = 0.0, b = 0.0;
    for (int i = 0; i < n; ++i) {
      const double th = 2.0 * std::numbers::pi * j * i / n;
      a += c[static_cast<std::size_t>(i)] * std::cos(th);
      b += c[static_cast<std::size_t>(i)] * std::sin(th);
    }
    v += 2.0 / n * (a * std::cos(j * phase) + b * std::sin(j * phase));
  }
  return v;
}

}  // namespace dynstab::kinematics
