// Synthetic load histories for the post-processing tests: a linear aerodynamic model
// (Eq. 3.3 with Cmα̇ and Cmq kept apart) evaluated along prescribed motions, written into
// the forces.csv columns. Independent of the library's fitting code.
#pragma once

#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "dynstab/postproc.hpp"

namespace synth {

inline constexpr double pi = 3.14159265358979323846;
inline constexpr double deg = pi / 180.0;

/// Linear longitudinal model about the reference point x_ref (D from the nose tip):
///   CN = CN0 + CNα α + CNα̇ α̇* + CNq q*,  Cm = Cm0 + Cmα α + Cmα̇ α̇* + Cmq q*,
/// α the angle of attack of the point x_ref, α̇* = dα/dτ, q* = dθ/dτ, τ = 2Vt/D.
struct LinearModel {
  double x_ref = 5.5;
  double CA0 = 0.45;
  double CN0 = 0.0, CN_alpha = 11.8, CN_alphadot = 0.0, CN_q = 0.0;
  double Cm0 = 0.0, Cm_alpha = -28.0, Cm_alphadot = 0.0, Cm_q = 0.0;
};

/// Pitch motion about the point x_c: θ(t) and its first two time derivatives.
struct PitchMotion {
  double x_c = 5.5;
  double mach = 1.89;
  std::function<double(double)> theta, theta_dot, theta_ddot;  // rad, rad per time unit
};

/// Harmonic pitch θ = α0 + αA sin(2kM t) (Eq. 3.1, solver time unit D/c∞).
inline PitchMotion harmonic_pitch(double x_c, double mach, double alpha0_deg, double amp_deg, double k) {
  const double w = 2.0 * k * mach, a0 = alpha0_deg * deg, aa = amp_deg * deg;
  PitchMotion m;
  m.x_c = x_c;
  m.mach = mach;
  m.theta = [=](double t) { return a0 + aa * std::sin(w * t); };
  m.theta_dot = [=](double t) { return aa * w * std::cos(w * t); };
  m.theta_ddot = [=](double t) { return -aa * w * w * std::sin(w * t); };
  return m;
}

/// Constant pitch rate q* from α_start (q = 2V q*/D = 2M q*).
inline PitchMotion constant_pitch(double x_c, double mach, double alpha_start_deg, double q_star) {
  const double q = 2.0 * mach * q_star, a0 = alpha_start_deg * deg;
  PitchMotion m;
  m.x_c = x_c;
  m.mach = mach;
  m.theta = [=](double t) { return a0 + q * t; };
  m.theta_dot = [=](double) { return q; };
  m.theta_ddot = [](double) { return 0.0; };
  return m;
}

/// Evaluates `model` along `motion` at times k·dt, k = 0..n_steps, and fills a history
/// with the moment about the motion's centre x_c. The point x_ref sees the plunge
/// α_ref = θ + 2 (x_ref − x_c) q* of a rotation about x_c.
inline dynstab::postproc::LoadHistory pitch_history(const LinearModel& model, const PitchMotion& motion, double dt,
                                                    int n_steps, const std::vector<std::string>& families = {}) {
  auto h = dynstab::io::make_load_history(families, static_cast<std::size_t>(n_steps) + 1);
  const double two_v = 2.0 * motion.mach;  // 2V/D
  const double lever = model.x_ref - motion.x_c;
  for (int k = 0; k <= n_steps; ++k) {
    const double t = k * dt;
    const double theta = motion.theta(t);
    const double q_star = motion.theta_dot(t) / two_v;           // dθ/dτ
    const double q_star_dot = motion.theta_ddot(t) / (two_v * two_v);  // d²θ/dτ²
    const double alpha = theta + 2.0 * lever * q_star;
    const double alpha_dot = q_star + 2.0 * lever * q_star_dot;
    const double cn = model.CN0 + model.CN_alpha * alpha + model.CN_alphadot * alpha_dot + model.CN_q * q_star;
    const double cm_ref =
        model.Cm0 + model.Cm_alpha * alpha + model.Cm_alphadot * alpha_dot + model.Cm_q * q_star;
    const std::size_t r = static_cast<std::size_t>(k);
    h.column("step")[r] = k;
    h.column("time")[r] = t;
    h.column("alpha_deg")[r] = theta / deg;
    h.column("q_star")[r] = q_star;
    h.column("CA")[r] = model.CA0;
    h.column("CN")[r] = cn;
    h.column("Cm")[r] = cm_ref + (motion.x_c - model.x_ref) * cn;  // moment about x_c
  }
  return h;
}

/// Adds seeded Gaussian noise of standard deviation sigma to a column.
inline void add_noise(dynstab::postproc::LoadHistory& h, const std::string& column, double sigma, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, sigma);
  for (double& v : h.column(column)) v += n(rng);
}

}  // namespace synth
