// The prescribed motions of the projectile (paper Chapter 3), in the one form the runs and
// the post-processing share.
//
// Units: lengths in D, time t in D/c∞ (ρ∞ = c∞ = 1), so the free-stream speed is V = M∞
// and a non-dimensional rate is x* = xD/(2V):
//   harmonic pitch (Eqs. 3.1–3.2):  α = α0 + αA sin(ω(t − t0)),  ω = 2kV  (k = ωD/(2V))
//   CPRM (Eqs. 3.10–3.11):          α = α_start + q t,           q = 2q*V, ends at t = Δα/q
//   CRRM (Eqs. 3.14–3.15):          φ = φ_start + p t,           p = 2p*V, ends at t = Δφ/|p|
// and a harmonic pitch may roll at p* at the same time (a composed motion). The attitude
// is R_y(α)·R_x(−φ) (dynstab/motion.hpp), whose body rates are
//   p = φ̇,  q = α̇ cos φ,  r = −α̇ sin φ                                    (Eqs. 3.11, 3.15).
#pragma once

#include <span>
#include <string_view>

namespace dynstab::kinematics {

/// The three motions of the paper; the order is that of the case file's [motion] types.
enum class MotionType { harmonic_pitch, constant_pitch_rate, constant_roll_rate };

/// "harmonic_pitch", "constant_pitch_rate", "constant_roll_rate".
std::string_view motion_type_name(MotionType type);

// ---- non-dimensional conversions (D = 1, c∞ = 1) --------------------------------------

/// V = M∞ c∞ with c∞ = 1.
inline double speed_of_mach(double mach) { return mach; }
/// The dimensional rate of a non-dimensional one: ω = 2kV (Eq. 3.2), q = 2q*V (Eq. 3.11),
/// p = 2p*V (Eq. 3.15), D = 1.
inline double rate_of_reduced(double reduced_rate, double speed) { return 2.0 * reduced_rate * speed; }
/// The non-dimensional rate x* = xD/(2V) of a rate x (k of ω, q* of q, p* of p).
inline double reduced_of_rate(double rate, double speed) { return rate * (1.0 / (2.0 * speed)); }

// ---- angles of time --------------------------------------------------------------------

/// a(t) = offset + rate·(t − t0) + amplitude·sin(omega·(t − t0)), in any angle unit (the
/// runs use radians, the load histories degrees) per unit of time.
struct AngleSchedule {
  double offset = 0.0;
  double rate = 0.0;
  double amplitude = 0.0;
  double omega = 0.0;
  double t0 = 0.0;  // start of the motion; the runs start at 0

  /// ω(t − t0), the phase of the harmonic part (the φ of Eqs. 3.3–3.9).
  double phase(double t) const { return omega * (t - t0); }
  double value(double t) const;
  double derivative(double t) const;
};

/// Body rates of the attitude R_y(α)·R_x(−φ), rad per D/c∞ (header comment).
struct BodyRates {
  double p = 0.0, q = 0.0, r = 0.0;
};
/// The same × D/(2V).
struct ReducedRates {
  double p_star = 0.0, q_star = 0.0, r_star = 0.0;
};

/// p = φ̇, q = α̇ cos φ, r = −α̇ sin φ at roll angle φ.
BodyRates body_rates(double phi, double alpha_dot, double phi_dot);
/// p*, q*, r* of the body rates at speed V.
ReducedRates reduced_rates(const BodyRates& rates, double speed);

/// The kinematic state of a prescribed motion at one instant (angles in rad).
struct MotionState {
  double t = 0.0;
  double alpha = 0.0, phi = 0.0;
  double alpha_dot = 0.0, phi_dot = 0.0;
  BodyRates rates;
  ReducedRates reduced;
};

/// A prescribed motion: pitch α(t) and roll φ(t) (rad) at the free-stream speed V, over
/// [0, duration].
struct PrescribedMotion {
  AngleSchedule pitch, roll;
  double speed = 1.0;     // V = M∞
  double duration = 0.0;  // D/c∞: whole periods, or the time to travel the angle

  MotionState at(double t) const;
  /// Harmonic pitch (αA ≠ 0 and ω ≠ 0), else constant pitch rate (q ≠ 0), else roll.
  MotionType type() const;
};

/// Harmonic pitch α = α0 + αA sin ωt, ω = 2kV, for `periods` periods; optionally rolling
/// from φ0 at p* (Eqs. 3.1–3.2). Angles in rad.
PrescribedMotion harmonic_pitch(double alpha0, double amplitude, double reduced_frequency, double periods,
                                double speed, double phi0 = 0.0, double roll_rate_star = 0.0);
/// CPRM: α = α_start + qt, q = 2q*V, until it has travelled `travel` (rad, of the sign of
/// q*), at roll attitude φ (Eqs. 3.10–3.11).
PrescribedMotion constant_pitch_rate(double alpha_start, double travel, double pitch_rate_star, double speed,
                                     double phi = 0.0);
/// CRRM: φ = φ_start + pt, p = 2p*V, through `roll_angle` (rad, > 0) at incidence α
/// (Eqs. 3.14–3.15).
PrescribedMotion constant_roll_rate(double alpha, double phi_start, double roll_angle, double roll_rate_star,
                                    double speed);

/// Period 2π/|ω| of a harmonic motion.
double period_of(double omega);

// ---- Fourier projection of a uniformly sampled periodic signal ------------------------

/// The first harmonic of N samples y_n at ωt_n = 2πn/N (n = 0..N−1), N ≥ 3:
///   y ≈ mean + in_phase·sin ωt + out_of_phase·cos ωt,
/// mean = Σy_n/N, in_phase = Σ 2y_n sin ωt_n/N, out_of_phase = Σ 2y_n cos ωt_n/N.
struct FirstHarmonic {
  double mean = 0.0, in_phase = 0.0, out_of_phase = 0.0;
};
FirstHarmonic first_harmonic(std::span<const double> samples);

/// The trigonometric interpolant of N = 2K + 1 samples c_n at ωt_n = 2πn/N, at phase ωt:
///   c(t) = a₀ + Σ_{j=1..K} (2/N)(A_j cos jωt + B_j sin jωt),
///   A_j = Σ c_n cos jωt_n,  B_j = Σ c_n sin jωt_n,  a₀ = Σ c_n / N.
/// (The sums of first_harmonic() are the j = 1 terms, accumulated term by term there and
/// summed before scaling here: each keeps the rounding its users have always had.)
double trigonometric_interpolant(std::span<const double> samples, double phase);

}  // namespace dynstab::kinematics
