// Constant pitch rate (Eqs. 3.10–3.13), constant roll rate (Eqs. 3.14–3.17), static runs.
#include <gtest/gtest.h>

#include <cmath>

#include "dynstab/errors.hpp"
#include "dynstab/postproc.hpp"
#include "synthetic.hpp"

namespace pp = dynstab::postproc;

namespace {

synth::LinearModel finner() {
  synth::LinearModel m;
  m.x_ref = 5.5;
  m.CN_alpha = 11.78;
  m.CN_q = 90.0;
  m.CN_alphadot = 30.0;
  m.Cm0 = 0.001;
  m.Cm_alpha = -28.0;
  m.Cm_q = -300.0;
  m.Cm_alphadot = -78.0;
  return m;
}

/// CPRM from −4° to 0° at q* (paper Table 4.5) with a start-up transient that decays
/// over the first quarter degree.
pp::LoadHistory cprm_run(const synth::LinearModel& m, double q_star, double mach = 1.89) {
  const double q = 2.0 * mach * q_star;  // rad per time unit
  const double duration = 4.0 * synth::deg / q;
  const int n = 4000;
  auto h = synth::pitch_history(m, synth::constant_pitch(m.x_ref, mach, -4.0, q_star), duration / n, n);
  const double tau = 0.02 * duration;
  const auto& t = h.column("time");
  auto& cm = h.column("Cm");
  for (std::size_t i = 0; i < t.size(); ++i) cm[i] += 0.05 * std::exp(-t[i] / tau);
  return h;
}

/// Constant roll rate p* at angle of attack: Cl = Cl0 + Clp p* plus a ripple at the fin
/// passage frequency (4 fins: period 90°) and a decaying start-up transient.
pp::LoadHistory crrm_run(double clp, double p_star, double travel_deg, double ripple, double mach = 1.89,
                         double cl0 = 0.0, int n = 6000) {
  const double p = 2.0 * mach * p_star;  // rad per time unit
  const double duration = std::abs(travel_deg * synth::deg / p);
  auto h = dynstab::io::make_load_history({}, static_cast<std::size_t>(n) + 1);
  for (int k = 0; k <= n; ++k) {
    const std::size_t r = static_cast<std::size_t>(k);
    const double t = duration * k / n;
    const double phi = p * t;  // rad
    h.column("step")[r] = k;
    h.column("time")[r] = t;
    h.column("phi_deg")[r] = phi / synth::deg;
    h.column("p_star")[r] = p_star;
    h.column("Cl")[r] = cl0 + clp * p_star + ripple * std::sin(4.0 * phi + 0.3) +
                        0.02 * std::exp(-t / (0.01 * duration));
  }
  return h;
}

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

}  // namespace

TEST(Cprm, RecoversPitchDampingFromTwoRatesAtTheTargetAngle) {
  const auto m = finner();
  const auto p1 = pp::cprm_point(cprm_run(m, 0.002), "Cm", -1.0);
  const auto p2 = pp::cprm_point(cprm_run(m, 0.003), "Cm", -1.0);
  EXPECT_NEAR(p1.q_star, 0.002, 1e-15);
  EXPECT_LT(rel(pp::cprm_damping(p1, p2), m.Cm_q + m.Cm_alphadot), 1e-6);
  // Eq. 3.11: C(α) itself.
  EXPECT_NEAR(p1.value, m.Cm0 + m.Cm_alpha * (-1.0 * synth::deg) + (m.Cm_q + m.Cm_alphadot) * 0.002, 1e-9);
  // The tangent of C(α) is Cmα once the transient has gone (paper Fig. 4.10).
  EXPECT_LT(rel(p1.slope, m.Cm_alpha), 1e-6);
}

TEST(Cprm, RecoversNormalForceDampingAndWorksForNegativeRates) {
  const auto m = finner();
  // Pitching nose down from +4° (q* < 0, paper Table 4.8 uses −0.002 and −0.003).
  auto down = [&](double q_star) {
    const double mach = 1.89, q = 2.0 * mach * q_star, duration = 4.0 * synth::deg / std::abs(q);
    return synth::pitch_history(m, synth::constant_pitch(m.x_ref, mach, 4.0, q_star), duration / 3000, 3000);
  };
  const auto a = pp::cprm_point(down(-0.002), "CN", 1.0);
  const auto b = pp::cprm_point(down(-0.003), "CN", 1.0);
  EXPECT_LT(rel(pp::cprm_damping(a, b), m.CN_q + m.CN_alphadot), 1e-6);
  EXPECT_LT(rel(pp::cprm_damping(pp::cprm_point(down(-0.002), "Cm", 1.0), pp::cprm_point(down(-0.003), "Cm", 1.0)),
                m.Cm_q + m.Cm_alphadot),
            1e-6);
}

TEST(Cprm, SingleRunAgainstAStaticCurveGivesTheSameDamping) {
  const auto m = finner();
  const auto p1 = pp::cprm_point(cprm_run(m, 0.002), "Cm", -1.0);
  pp::StaticCurve st;
  for (double a : {-4.0, -2.0, 0.0, 2.0}) {
    st.alpha_deg.push_back(a);
    st.value.push_back(m.Cm0 + m.Cm_alpha * a * synth::deg);
  }
  EXPECT_LT(rel(pp::cprm_damping(p1, st), m.Cm_q + m.Cm_alphadot), 1e-6);
  pp::StaticCurve narrow{{0.0, 2.0}, {0.0, 1.0}};
  EXPECT_THROW(pp::cprm_damping(p1, narrow), dynstab::InputError);
}

TEST(Cprm, RecoversDampingFromNoisyRunsWithTheSmoothedReading) {
  const auto m = finner();
  auto r1 = cprm_run(m, 0.002);
  auto r2 = cprm_run(m, 0.004);
  const double sigma = 2e-4;
  synth::add_noise(r1, "Cm", sigma, 11u);
  synth::add_noise(r2, "Cm", sigma, 12u);
  pp::CprmOptions o;
  o.smooth = true;
  o.tangent_half_width_deg = 0.5;
  const auto p1 = pp::cprm_point(r1, "Cm", -1.0, o);
  const auto p2 = pp::cprm_point(r2, "Cm", -1.0, o);
  // Value of a least-squares line at the window centre: σ/√n per run, n = samples in ±0.5°.
  const double n = 4000.0 * (1.0 / 4.0);
  const double se = std::sqrt(2.0) * sigma / std::sqrt(n) / (0.004 - 0.002);
  ASSERT_LT(se, 0.01 * 378.0);
  EXPECT_NEAR(pp::cprm_damping(p1, p2), m.Cm_q + m.Cm_alphadot, 5.0 * se);
}

TEST(Cprm, RejectsATargetTheRunNeverReachesAndEqualRates) {
  const auto m = finner();
  const auto run = cprm_run(m, 0.002);
  try {
    pp::cprm_point(run, "Cm", 1.0);
    FAIL() << "expected an InputError";
  } catch (const dynstab::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("never reaches the target 1 deg"), std::string::npos) << e.what();
  }
  const auto p = pp::cprm_point(run, "Cm", -1.0);
  EXPECT_THROW(pp::cprm_damping(p, p), dynstab::InputError);
}

TEST(Crrm, RecoversRollDampingFromTwoRatesOverWholeFinPassages) {
  const double clp = -22.4;  // data/reference Table IX, M 1.832
  const double cl0 = 0.003;  // a small asymmetry: Eq. 3.16 removes it, Eq. 3.17 would not
  const auto a1 = pp::roll_average(crrm_run(clp, 0.005, 400.0, 0.01, 1.89, cl0));
  const auto a2 = pp::roll_average(crrm_run(clp, 0.01, 400.0, 0.01, 1.89, cl0));
  EXPECT_EQ(a1.per_period.size(), 3u);  // 4 whole passages of 90°, the first skipped
  EXPECT_NEAR(a1.phi_begin_deg, 90.0, 1e-9);
  EXPECT_NEAR(a1.phi_end_deg, 360.0, 1e-9);
  EXPECT_NEAR(a1.p_star, 0.005, 1e-15);
  EXPECT_LT(rel(pp::crrm_damping(a1, a2), clp), 1e-6);
  for (double v : a1.per_period) EXPECT_NEAR(v, cl0 + clp * 0.005, 1e-7);
}

TEST(Crrm, SingleRateUsesRollSymmetry) {
  const double clp = -18.3;
  const auto a = pp::roll_average(crrm_run(clp, 0.01, 800.0, 0.02));
  EXPECT_LT(rel(pp::crrm_damping(a), clp), 1e-6);
  pp::RollOptions rev;
  rev.window = pp::RollWindow::revolutions;
  rev.skip_periods = 1;
  const auto b = pp::roll_average(crrm_run(clp, 0.01, 800.0, 0.02), "Cl", rev);
  EXPECT_EQ(b.per_period.size(), 1u);
  EXPECT_LT(rel(pp::crrm_damping(b), clp), 1e-6);
  // Negative roll rate: the same Clp.
  const auto neg = pp::roll_average(crrm_run(clp, -0.01, -400.0, 0.02));
  EXPECT_LT(rel(pp::crrm_damping(neg), clp), 1e-6);
}

TEST(Crrm, AveragesAfterAnAngleWhenTheRunIsShorterThanAFinPassage) {
  // Paper Table 4.10: 30° of roll at α = 0, where Cl does not depend on φ (no ripple).
  const double clp = -20.0;
  const auto run = crrm_run(clp, 0.01, 30.0, 0.0);
  EXPECT_THROW(pp::roll_average(run), dynstab::InputError);
  pp::RollOptions o;
  o.window = pp::RollWindow::after_angle;
  o.skip_deg = 10.0;
  const auto a = pp::roll_average(run, "Cl", o);
  EXPECT_LT(rel(pp::crrm_damping(a), clp), 1e-6);
  EXPECT_EQ(pp::parse_roll_window("after_angle"), pp::RollWindow::after_angle);
  EXPECT_THROW(pp::parse_roll_window("sideways"), dynstab::InputError);
}

TEST(Crrm, AFinPassageRippleBiasesAnAverageOverAPartialPassage) {
  // The reason for whole passages: averaging over 90–225° keeps half a ripple period.
  const double clp = -20.0;
  const auto run = crrm_run(clp, 0.01, 225.0, 0.05);
  pp::RollOptions o;
  o.window = pp::RollWindow::after_angle;
  o.skip_deg = 90.0;
  EXPECT_GT(rel(pp::crrm_damping(pp::roll_average(run, "Cl", o)), clp), 0.05);
  EXPECT_LT(rel(pp::crrm_damping(pp::roll_average(run)), clp), 1e-6);
}

TEST(StaticRuns, GiveValuesAndFiniteDifferenceSlopes) {
  auto a = dynstab::io::make_load_history({}, 3);
  auto b = dynstab::io::make_load_history({}, 3);
  a.column("alpha_deg") = {1.0, 1.0, 1.0};
  b.column("alpha_deg") = {2.0, 2.0, 2.0};
  a.column("Cm") = {9.0, -0.49, -0.47};
  b.column("Cm") = {9.0, -0.98, -0.96};
  EXPECT_NEAR(pp::static_value(a, "Cm", 2), -0.48, 1e-15);
  EXPECT_NEAR(pp::static_slope(a, b, "Cm", 2), -0.49 / synth::deg, 1e-12);
  EXPECT_THROW(pp::static_slope(a, a, "Cm"), dynstab::InputError);
  EXPECT_THROW(pp::static_value(a, "Cm", 4), dynstab::InputError);
}

TEST(Cprm, ReadsATargetJustBeyondTheLastStep) {
  // A run whose last step stops a fraction of a step short of alpha_end = 0.
  const auto m = finner();
  auto run = cprm_run(m, 0.002);
  const auto& a = run.column("alpha_deg");
  const double step = a[1] - a[0];
  for (auto& col : run.values) col.pop_back();  // now ends one step before 0°
  EXPECT_NEAR(run.column("alpha_deg").back(), -step, 1e-12);
  const auto p = pp::cprm_point(run, "Cm", 0.0);
  EXPECT_NEAR(p.value, m.Cm0 + (m.Cm_q + m.Cm_alphadot) * 0.002, 1e-9);
  EXPECT_THROW(pp::cprm_point(run, "Cm", 3.0 * step), dynstab::InputError);  // 4 steps beyond
}
