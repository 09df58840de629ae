// The kinematics of the prescribed motions against their definitions (paper Eqs. 3.1–3.2,
// 3.9–3.11, 3.14–3.15): α(t) and φ(t) at chosen times, the body rates and their
// non-dimensional forms, each motion's type and duration; and the Fourier projection of a
// uniformly sampled a + b sin + c cos (plus higher harmonics) recovering a, b, c.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "dynstab/errors.hpp"
#include "dynstab/kinematics.hpp"

namespace dynstab::kinematics {
namespace {

constexpr double pi = std::numbers::pi;
constexpr double deg = pi / 180.0;

TEST(Kinematics, ConversionsFollowTheDefinitionsOfTheReducedRates) {
  EXPECT_EQ(speed_of_mach(1.89), 1.89);
  EXPECT_NEAR(rate_of_reduced(0.1, 1.89), 0.378, 1e-16);    // ω = 2kV (Eq. 3.2)
  EXPECT_NEAR(rate_of_reduced(-0.002, 1.89), -0.00756, 1e-17);  // q = 2q*V (Eq. 3.11)
  EXPECT_NEAR(reduced_of_rate(0.05, 2.5), 0.01, 1e-17);     // p* = pD/(2V) (Eq. 3.15)
  for (double x : {1e-5, 0.003, 0.2, 1.7}) EXPECT_NEAR(reduced_of_rate(rate_of_reduced(x, 0.8), 0.8), x, 4e-16 * x);
  EXPECT_NEAR(period_of(0.378), 2.0 * pi / 0.378, 1e-13);
  EXPECT_EQ(period_of(-0.378), period_of(0.378));
}

TEST(Kinematics, NamesTheMotionTypesAsTheCaseFileDoes) {
  EXPECT_EQ(motion_type_name(MotionType::harmonic_pitch), "harmonic_pitch");
  EXPECT_EQ(motion_type_name(MotionType::constant_pitch_rate), "constant_pitch_rate");
  EXPECT_EQ(motion_type_name(MotionType::constant_roll_rate), "constant_roll_rate");
}

TEST(Kinematics, AngleScheduleIsOffsetPlusRatePlusSineFromItsStart) {
  const AngleSchedule a{0.5, 0.25, 0.1, 2.0, 3.0};  // t0 = 3
  EXPECT_EQ(a.value(3.0), 0.5);
  EXPECT_EQ(a.phase(3.0), 0.0);
  EXPECT_NEAR(a.phase(3.0 + pi / 4.0), pi / 2.0, 1e-15);
  EXPECT_NEAR(a.value(3.0 + pi / 4.0), 0.5 + 0.25 * pi / 4.0 + 0.1, 1e-15);
  EXPECT_NEAR(a.derivative(3.0), 0.25 + 0.1 * 2.0, 1e-16);
  EXPECT_NEAR(a.derivative(3.0 + pi / 4.0), 0.25, 1e-16);
  // t0 = 0 is a(t) = a0 + ȧ t + A sin ωt itself, to the digit.
  const AngleSchedule b{0.1, 0.02, 0.03, 0.7};
  for (double t : {0.0, 0.3, 1.7, 12.25})
    EXPECT_EQ(b.value(t), 0.1 + 0.02 * t + 0.03 * std::sin(0.7 * t)) << t;
}

TEST(Kinematics, HarmonicPitchFollowsEq31AndItsPitchRateIsKAlphaACos) {
  const double mach = 1.89, k = 0.1, amp = 1.0 * deg, alpha0 = 2.0 * deg;
  const PrescribedMotion m = harmonic_pitch(alpha0, amp, k, 3.0, speed_of_mach(mach));
  const double omega = 2.0 * k * mach;
  EXPECT_EQ(m.type(), MotionType::harmonic_pitch);
  EXPECT_NEAR(m.pitch.omega, omega, 1e-16);
  EXPECT_NEAR(m.duration, 3.0 * 2.0 * pi / omega, 1e-12);
  EXPECT_EQ(m.at(0.0).alpha, alpha0);
  // A quarter period: the top of the swing, α̇ = 0.
  const MotionState top = m.at(pi / (2.0 * omega));
  EXPECT_NEAR(top.alpha, alpha0 + amp, 1e-16);
  EXPECT_NEAR(top.reduced.q_star, 0.0, 1e-18);
  // q* = kαA cos ωt (Eq. 3.9 with q = α̇ at φ = 0).
  for (double t : {0.0, 1.0, 7.5, 20.0}) {
    const MotionState s = m.at(t);
    EXPECT_NEAR(s.alpha, alpha0 + amp * std::sin(omega * t), 1e-16) << t;
    EXPECT_NEAR(s.alpha_dot, amp * omega * std::cos(omega * t), 1e-16) << t;
    EXPECT_NEAR(s.reduced.q_star, k * amp * std::cos(omega * t), 1e-16) << t;
    EXPECT_EQ(s.phi, 0.0);
    EXPECT_EQ(s.reduced.p_star, 0.0);
    EXPECT_EQ(s.reduced.r_star, 0.0);
  }
}

TEST(Kinematics, ConstantPitchRateTravelsItsAngleAtQStar) {
  const double mach = 1.89, q_star = -0.002;
  const PrescribedMotion m = constant_pitch_rate(2.0 * deg, -2.0 * deg, q_star, speed_of_mach(mach), 0.0);
  EXPECT_EQ(m.type(), MotionType::constant_pitch_rate);
  const double q = 2.0 * q_star * mach;  // Eq. 3.11
  EXPECT_NEAR(m.pitch.rate, q, 1e-18);
  EXPECT_NEAR(m.duration, -2.0 * deg / q, 1e-10);  // Eq. 3.10: Δα = qΔt
  EXPECT_NEAR(m.at(m.duration).alpha, 0.0, 1e-16);
  for (double t : {0.0, 0.5 * m.duration, m.duration}) {
    const MotionState s = m.at(t);
    EXPECT_NEAR(s.alpha, 2.0 * deg + q * t, 1e-16) << t;
    EXPECT_NEAR(s.reduced.q_star, q_star, 1e-17) << t;
    EXPECT_EQ(s.rates.p, 0.0);
  }
}

TEST(Kinematics, ConstantRollRateRollsThroughItsAngleAtPStar) {
  const double mach = 2.5, p_star = 0.01;
  const PrescribedMotion m = constant_roll_rate(0.0, 10.0 * deg, 30.0 * deg, p_star, speed_of_mach(mach));
  EXPECT_EQ(m.type(), MotionType::constant_roll_rate);
  EXPECT_NEAR(m.roll.rate, 0.05, 1e-17);            // p = 2p*V (Eq. 3.15)
  EXPECT_NEAR(m.duration, 30.0 * deg / 0.05, 1e-12);
  const MotionState end = m.at(m.duration);
  EXPECT_NEAR(end.phi, 40.0 * deg, 1e-15);
  EXPECT_NEAR(end.reduced.p_star, p_star, 1e-17);
  EXPECT_EQ(end.rates.q, 0.0);
  EXPECT_EQ(end.rates.r, 0.0);
  // A negative rate rolls the other way for the same time.
  const PrescribedMotion back = constant_roll_rate(0.0, 0.0, 30.0 * deg, -p_star, speed_of_mach(mach));
  EXPECT_EQ(back.duration, m.duration);
  EXPECT_NEAR(back.at(back.duration).phi, -30.0 * deg, 1e-15);
}

TEST(Kinematics, ComposedPitchAndRollSplitsThePitchRateBetweenQAndR) {
  // p = φ̇, q = α̇ cos φ, r = −α̇ sin φ.
  const BodyRates w = body_rates(pi / 2.0, 0.3, 0.2);
  EXPECT_EQ(w.p, 0.2);
  EXPECT_NEAR(w.q, 0.0, 1e-16);
  EXPECT_NEAR(w.r, -0.3, 1e-16);
  const ReducedRates s = reduced_rates(w, 1.5);
  EXPECT_NEAR(s.p_star, 0.2 / 3.0, 3e-17);
  EXPECT_NEAR(s.r_star, -0.1, 3e-17);

  const double mach = 2.0, k = 0.05, amp = 1.0 * deg, roll = 0.01;
  const PrescribedMotion m = harmonic_pitch(0.0, amp, k, 1.0, speed_of_mach(mach), 0.0, roll);
  EXPECT_EQ(m.type(), MotionType::harmonic_pitch);
  const double omega = 2.0 * k * mach, p = 2.0 * roll * mach;
  for (double t : {0.0, 3.0, 11.0}) {
    const MotionState st = m.at(t);
    const double alpha_dot = amp * omega * std::cos(omega * t);
    EXPECT_NEAR(st.phi, p * t, 1e-16) << t;
    EXPECT_NEAR(st.reduced.p_star, roll, 1e-17) << t;
    EXPECT_NEAR(st.reduced.q_star, alpha_dot * std::cos(p * t) / (2.0 * mach), 1e-17) << t;
    EXPECT_NEAR(st.reduced.r_star, -alpha_dot * std::sin(p * t) / (2.0 * mach), 1e-17) << t;
  }
}

std::vector<double> sampled(int n, double a, double b, double c) {
  std::vector<double> y;
  for (int i = 0; i < n; ++i) {
    const double wt = 2.0 * pi * i / n;
    // The harmonics 2 and 3 are resolved by N >= 7 and orthogonal to the first.
    y.push_back(a + b * std::sin(wt) + c * std::cos(wt) + 0.1 * std::cos(2 * wt) - 0.05 * std::sin(3 * wt));
  }
  return y;
}

TEST(Kinematics, FirstHarmonicOfSamplesRecoversTheFourierCoefficients) {
  for (int n : {7, 9, 64, 101}) {
    const FirstHarmonic h = first_harmonic(sampled(n, 0.3, -1.2, 0.25));
    EXPECT_NEAR(h.mean, 0.3, 1e-14) << n;
    EXPECT_NEAR(h.in_phase, -1.2, 1e-14) << n;
    EXPECT_NEAR(h.out_of_phase, 0.25, 1e-14) << n;
  }
  const std::vector<double> two{1.0, 2.0};
  EXPECT_THROW(first_harmonic(two), InputError);
}

TEST(Kinematics, TrigonometricInterpolantPassesThroughTheSamplesAndResolvesKHarmonics) {
  const int n = 7;
  const std::vector<double> y = sampled(n, 0.3, -1.2, 0.25);
  for (int i = 0; i < n; ++i)
    EXPECT_NEAR(trigonometric_interpolant(y, 2.0 * pi * i / n), y[static_cast<std::size_t>(i)], 1e-14) << i;
  for (double wt : {0.1, 1.0, 2.5, 5.9}) {
    const double exact = 0.3 - 1.2 * std::sin(wt) + 0.25 * std::cos(wt) + 0.1 * std::cos(2 * wt) - 0.05 * std::sin(3 * wt);
    EXPECT_NEAR(trigonometric_interpolant(y, wt), exact, 1e-14) << wt;
  }
  // Its first harmonic is first_harmonic()'s.
  const std::vector<double> f = sampled(5, 0.7, 0.4, -0.9);
  const FirstHarmonic h = first_harmonic(f);
  EXPECT_NEAR(trigonometric_interpolant(f, pi / 2.0) - trigonometric_interpolant(f, 3.0 * pi / 2.0), 2.0 * h.in_phase,
              1e-14);
}

}  // namespace
}  // namespace dynstab::kinematics
