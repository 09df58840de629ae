// Reference-point (CG) transfer: static loads against a direct cross product, dynamic
// derivatives against direct synthetic runs about the other point.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "dynstab/postproc.hpp"
#include "synthetic.hpp"

namespace pp = dynstab::postproc;

namespace {

using Vec = std::array<double, 3>;

Vec cross(const Vec& a, const Vec& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

/// Coefficients of a force F (mesh frame, in units of q∞S) applied at r, about the point
/// (x_ref, 0, 0), by the README's conventions: M = (r − r_ref) × F, CA = Fx, CY = Fy,
/// CN = Fz, Cl = −Mx, Cm = My, Cn = −Mz (lengths in D).
pp::Coefficients direct(const std::vector<std::pair<Vec, Vec>>& forces, double x_ref) {
  pp::Coefficients c;
  for (const auto& [r, f] : forces) {
    const Vec m = cross({r[0] - x_ref, r[1], r[2]}, f);
    c.CA += f[0];
    c.CY += f[1];
    c.CN += f[2];
    c.Cl += -m[0];
    c.Cm += m[1];
    c.Cn += -m[2];
  }
  return c;
}

void expect_same(const pp::Coefficients& a, const pp::Coefficients& b, double tol) {
  EXPECT_NEAR(a.CA, b.CA, tol);
  EXPECT_NEAR(a.CY, b.CY, tol);
  EXPECT_NEAR(a.CN, b.CN, tol);
  EXPECT_NEAR(a.Cl, b.Cl, tol);
  EXPECT_NEAR(a.Cm, b.Cm, tol);
  EXPECT_NEAR(a.Cn, b.Cn, tol);
}

synth::LinearModel finner(bool with_alphadot) {
  synth::LinearModel m;
  m.x_ref = 5.5;
  m.CN0 = 0.02;
  m.CN_alpha = 11.78;
  m.CN_q = 90.0;
  m.CN_alphadot = with_alphadot ? 30.0 : 0.0;
  m.Cm0 = -0.004;
  m.Cm_alpha = -28.0;
  m.Cm_q = with_alphadot ? -300.0 : -378.0;
  m.Cm_alphadot = with_alphadot ? -78.0 : 0.0;
  return m;
}

/// Harmonic pitch about x_c, M 1.89, k, αA = 1°, fitted for Cm and CN.
pp::PitchDerivatives harmonic_about(const synth::LinearModel& m, double x_c, double k, pp::Method method) {
  pp::HarmonicMotion h;
  h.amplitude_deg = 1.0;
  h.reduced_frequency = k;
  h.mach = 1.89;
  const double dt = h.period() / 1200.3;
  const auto hist = synth::pitch_history(m, synth::harmonic_pitch(x_c, h.mach, 0.0, 1.0, k), dt, 4 * 1200 + 1);
  const auto cm = pp::fit_harmonic(hist, "Cm", h);
  const auto cn = pp::fit_harmonic(hist, "CN", h);
  const auto& c = method == pp::Method::harmonic_lsq ? cm.all.lsq : cm.all.fourier;
  const auto& n = method == pp::Method::harmonic_lsq ? cn.all.lsq : cn.all.fourier;
  return {x_c, n.static_derivative, c.static_derivative, n.damping, c.damping};
}

}  // namespace

TEST(CgTransfer, StaticMomentMatchesADirectCrossProductOfPointForces) {
  // Pressure forces at known points: a fin load aft, a nose load forward, off-axis ones.
  const std::vector<std::pair<Vec, Vec>> forces = {
      {{9.5, 0.0, 0.9}, {0.1, 0.0, 0.8}},
      {{1.5, 0.2, -0.1}, {0.3, -0.05, 0.35}},
      {{10.0, -0.3, 0.25}, {0.2, 0.4, -0.1}},
  };
  for (double x_a : {5.5, 6.1}) {
    for (double x_b : {4.0, 5.5, 6.0, 8.5}) {
      expect_same(pp::transfer_static(direct(forces, x_a), x_a, x_b), direct(forces, x_b), 1e-13);
    }
  }
  // Sign check in words: an upward force aft of the CG pitches the nose down.
  const auto c = direct({{{9.5, 0.0, 0.0}, {0.0, 0.0, 1.0}}}, 5.5);
  EXPECT_LT(c.Cm, 0.0);
  EXPECT_NEAR(c.Cm, -4.0, 1e-15);
}

TEST(CgTransfer, HistoryTransferMovesTotalsAndEveryPatch) {
  auto h = dynstab::io::make_load_history({"nose", "fin1"}, 2);
  for (std::size_t r = 0; r < 2; ++r) {
    h.column("nose.CN")[r] = 0.3 + r;
    h.column("nose.Cm")[r] = 0.9;
    h.column("nose.CY")[r] = 0.1;
    h.column("fin1.CN")[r] = 0.5;
    h.column("fin1.Cm")[r] = -1.7 - r;
    h.column("fin1.Cn")[r] = 0.2;
    for (const char* c : {"CN", "Cm", "CY", "Cn"}) {
      h.column(c)[r] = h.column(std::string("nose.") + c)[r] + h.column(std::string("fin1.") + c)[r];
    }
  }
  const auto with = pp::with_components(h, {{"front", {"nose"}}});
  const auto moved = pp::transfer_history(with, 5.5, 6.5);
  for (std::size_t r = 0; r < 2; ++r) {
    EXPECT_NEAR(moved.column("Cm")[r], h.column("Cm")[r] + 1.0 * h.column("CN")[r], 1e-15);
    EXPECT_NEAR(moved.column("fin1.Cm")[r], h.column("fin1.Cm")[r] + 1.0 * h.column("fin1.CN")[r], 1e-15);
    EXPECT_NEAR(moved.column("front.Cm")[r], moved.column("nose.Cm")[r], 1e-15);
    EXPECT_NEAR(moved.column("Cn")[r], h.column("Cn")[r] + 1.0 * h.column("CY")[r], 1e-15);
    EXPECT_EQ(moved.column("CN")[r], h.column("CN")[r]);
  }
  EXPECT_LT(pp::patch_sum_mismatch(moved), 1e-14);
}

TEST(CgTransfer, StaticDerivativeFollowsTheReferenceFormula) {
  // data/reference README: Cmα(x) = Cmα(5.5) + CNα (x − 5.5); checked on the moments of runs at
  // two angles of attack about 5.5 moved to 6.5, independent of transfer_pitch.
  const auto m = finner(false);
  synth::PitchMotion still = synth::constant_pitch(5.5, 1.89, 0.0, 0.0);
  auto at = [&](double alpha_deg) {
    still.theta = [=](double) { return alpha_deg * synth::deg; };
    return pp::transfer_history(synth::pitch_history(m, still, 0.1, 3), 5.5, 6.5);
  };
  const double slope = pp::static_slope(at(0.0), at(1.0), "Cm");
  EXPECT_NEAR(slope, m.Cm_alpha + m.CN_alpha * 1.0, 1e-9);
  pp::PitchDerivatives a{5.5, m.CN_alpha, m.Cm_alpha, 0.0, 0.0};
  EXPECT_NEAR(pp::transfer_pitch(a, 6.5).Cm_alpha, slope, 1e-9);
}

TEST(CgTransfer, PitchDampingFromOneRunAgreesWithDirectRunsAboutOtherPoints) {
  const auto m = finner(true);
  const double k = 0.1;
  for (auto method : {pp::Method::harmonic_lsq, pp::Method::harmonic_fourier}) {
    const auto about_a = harmonic_about(m, 5.5, k, method);
    for (double x_b : {5.0, 6.0, 6.5, 8.5}) {
      SCOPED_TRACE("x_b = " + std::to_string(x_b));
      const auto direct_b = harmonic_about(m, x_b, k, method);
      const auto moved = pp::transfer_pitch(about_a, x_b);
      const double d = x_b - 5.5;
      // Damping sums: exact in the linear model.
      EXPECT_NEAR(moved.Cm_damping, direct_b.Cm_damping, 1e-6 * std::abs(direct_b.Cm_damping) + 1e-6);
      EXPECT_NEAR(moved.CN_damping, direct_b.CN_damping, 1e-6 * std::abs(direct_b.CN_damping) + 1e-6);
      // In-phase derivatives: the direct run about b also sees the q̇* term of the plunge,
      // 2 d k² Cα̇ about b (transfer.cpp); the transfer cannot know Cα̇ alone.
      const double cm_alphadot_b = m.Cm_alphadot + d * m.CN_alphadot;
      EXPECT_NEAR(direct_b.Cm_alpha - moved.Cm_alpha, 2.0 * d * k * k * cm_alphadot_b, 1e-6);
      EXPECT_NEAR(direct_b.CN_alpha - moved.CN_alpha, 2.0 * d * k * k * m.CN_alphadot, 1e-6);
    }
  }
}

TEST(CgTransfer, AllFourDerivativesAgreeWithDirectRunsWithoutAlphaDotTerms) {
  const auto m = finner(false);
  const auto about_a = harmonic_about(m, 5.5, 0.1, pp::Method::harmonic_lsq);
  for (double x_b : {4.0, 6.0, 8.5}) {
    const auto direct_b = harmonic_about(m, x_b, 0.1, pp::Method::harmonic_lsq);
    const auto moved = pp::transfer_pitch(about_a, x_b);
    EXPECT_NEAR(moved.Cm_alpha, direct_b.Cm_alpha, 1e-8);
    EXPECT_NEAR(moved.CN_alpha, direct_b.CN_alpha, 1e-8);
    EXPECT_NEAR(moved.Cm_damping, direct_b.Cm_damping, 1e-6);
    EXPECT_NEAR(moved.CN_damping, direct_b.CN_damping, 1e-6);
  }
}

TEST(CgTransfer, ComposesAndInverts) {
  const pp::PitchDerivatives a{5.5, 11.78, -28.0, 120.0, -378.0};
  const auto via = pp::transfer_pitch(pp::transfer_pitch(a, 6.1), 8.5);
  const auto once = pp::transfer_pitch(a, 8.5);
  EXPECT_NEAR(via.Cm_damping, once.Cm_damping, 1e-10);
  EXPECT_NEAR(via.CN_damping, once.CN_damping, 1e-10);
  EXPECT_NEAR(via.Cm_alpha, once.Cm_alpha, 1e-12);
  const auto back = pp::transfer_pitch(once, 5.5);
  EXPECT_NEAR(back.Cm_damping, a.Cm_damping, 1e-10);
  EXPECT_NEAR(back.CN_damping, a.CN_damping, 1e-10);
  EXPECT_NEAR(back.Cm_alpha, a.Cm_alpha, 1e-12);
}

TEST(CgTransfer, ReproducesTheQuasiSteadyDampingOfALiftingSurface) {
  // Independent of the linear-model derivation: a surface at x_f with normal-force slope
  // CNα_f sees, in a pitch about x at rate q*, α_f = θ + 2 (x_f − x) q*, so about x
  //   CNα = CNα_f, Cmα = −CNα_f (x_f − x), CNq = 2 CNα_f (x_f − x), Cmq = −2 CNα_f (x_f − x)².
  // Fins at 9.5 D and a nose load at 2 D (Basic Finner-like magnitudes).
  struct Surface {
    double x, cn_alpha;
  };
  const Surface surfaces[] = {{9.5, 8.5}, {2.0, 3.3}};
  auto about = [&](double x) {
    pp::PitchDerivatives d{x, 0, 0, 0, 0};
    for (const auto& s : surfaces) {
      const double l = s.x - x;
      d.CN_alpha += s.cn_alpha;
      d.Cm_alpha += -s.cn_alpha * l;
      d.CN_damping += 2.0 * s.cn_alpha * l;
      d.Cm_damping += -2.0 * s.cn_alpha * l * l;
    }
    return d;
  };
  const auto from = about(5.5);
  for (double x : {5.0, 6.0, 6.5, 8.5, 12.0}) {
    const auto moved = pp::transfer_pitch(from, x);
    const auto exact = about(x);
    EXPECT_NEAR(moved.CN_alpha, exact.CN_alpha, 1e-12);
    EXPECT_NEAR(moved.Cm_alpha, exact.Cm_alpha, 1e-12);
    EXPECT_NEAR(moved.CN_damping, exact.CN_damping, 1e-11);
    EXPECT_NEAR(moved.Cm_damping, exact.Cm_damping, 1e-10);
  }
}
