// Forced harmonic pitch: Cmα and Cmq + Cmα̇ (and the CN counterparts) from C(t).
//
// Motion (Eq. 3.1): α(t) = α0 + αA sin φ, φ = ω (t − t0), ω = 2kM in solver time
// (HarmonicMotion, dynstab/kinematics.hpp).
// Linear response (Eqs. 3.3–3.4): C = C0 + Cα αA sin φ + (Cq + Cα̇) k αA cos φ, so with
// C = A0 + A1 sin φ + A2 cos φ (Eq. 3.5): Cα = A1/αA, Cq + Cα̇ = A2/(k αA) (Eq. 3.8).
//   least squares: {A} = (XᵀX)⁻¹ Xᵀ{C} on the samples of the window (Eqs. 3.6–3.7);
//   Fourier:       A2 = (2/L) ∫ C cos φ dt over whole periods (Eq. 3.9, trapezoidal),
//                  A1 = (2/L) ∫ C sin φ dt, A0 = (1/L) ∫ C dt.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "dynstab/errors.hpp"
#include "dynstab/postproc.hpp"
#include "signal.hpp"

namespace dynstab::postproc {
namespace {

using detail::deg;

void check_motion(const HarmonicMotion& m, const HarmonicOptions& o, const std::string& who) {
  auto bad = [&](const std::string& what) { return InputError(who + ": " + what); };
  if (!(m.amplitude_deg > 0.0) || !std::isfinite(m.amplitude_deg)) throw bad("amplitude_deg must be > 0");
  if (!(m.reduced_frequency > 0.0) || !std::isfinite(m.reduced_frequency)) throw bad("reduced_frequency must be > 0");
  if (!(m.mach > 0.0) || !std::isfinite(m.mach)) throw bad("mach must be > 0");
  if (!std::isfinite(m.alpha0_deg) || !std::isfinite(m.t0)) throw bad("alpha0_deg and t0 must be finite");
  if (o.skip_periods < 0) throw bad("skip_periods must be >= 0");
  if (o.max_periods < 0) throw bad("max_periods must be >= 0 (0: all)");
}

HarmonicCoefficients derivatives_of(double a0, double a1, double a2, const HarmonicMotion& m) {
  const double amp = m.amplitude_deg * deg;
  return {a0, a1, a2, a1 / amp, a2 / (m.reduced_frequency * amp)};
}

HarmonicWindow fit_window(std::span<const double> t, std::span<const double> c, const HarmonicMotion& m,
                          int first_period, int n_periods) {
  const double T = m.period();
  const kinematics::AngleSchedule alpha = m.alpha_deg();
  HarmonicWindow win;
  win.first_period = first_period;
  win.n_periods = n_periods;
  win.t_begin = m.t0 + first_period * T;
  win.t_end = m.t0 + (first_period + n_periods) * T;

  // 1. Least squares on the samples in the window (Eqs. 3.6–3.7).
  const auto [lo, hi] = detail::sample_range(t, win.t_begin, win.t_end);
  win.n_samples = hi - lo;
  Eigen::Matrix3d xtx = Eigen::Matrix3d::Zero();
  Eigen::Vector3d xtc = Eigen::Vector3d::Zero();
  for (std::size_t i = lo; i < hi; ++i) {
    const double ph = alpha.phase(t[i]);
    const Eigen::Vector3d x(1.0, std::sin(ph), std::cos(ph));
    xtx += x * x.transpose();
    xtc += x * c[i];
  }
  const Eigen::Vector3d a = xtx.ldlt().solve(xtc);
  double ss = 0.0;
  for (std::size_t i = lo; i < hi; ++i) {
    const double ph = alpha.phase(t[i]);
    const double r = c[i] - (a[0] + a[1] * std::sin(ph) + a[2] * std::cos(ph));
    ss += r * r;
  }
  win.rms_residual = win.n_samples ? std::sqrt(ss / static_cast<double>(win.n_samples)) : 0.0;
  win.lsq = derivatives_of(a[0], a[1], a[2], m);

  // 2. Fourier coefficients over the whole periods (Eq. 3.9).
  //    The mean is taken out before the sine and cosine integrals: ∫ sin and ∫ cos over
  //    whole periods vanish, so this changes nothing but the quadrature error of a large
  //    C0 (α0 ≠ 0) on windows whose ends fall between samples.
  const double len = win.t_end - win.t_begin;
  const std::size_t i0 = lo > 0 ? lo - 1 : 0, i1 = std::min(hi + 1, t.size());  // window and one more each side
  const auto tw = t.subspan(i0, i1 - i0);
  const double f0 = detail::integrate(tw, c.subspan(i0, i1 - i0), win.t_begin, win.t_end, [](double) { return 1.0; }) / len;
  std::vector<double> c_centred(c.begin() + static_cast<std::ptrdiff_t>(i0), c.begin() + static_cast<std::ptrdiff_t>(i1));
  for (double& v : c_centred) v -= f0;
  const double f1 =
      2.0 / len * detail::integrate(tw, c_centred, win.t_begin, win.t_end, [&](double x) { return std::sin(alpha.phase(x)); });
  const double f2 =
      2.0 / len * detail::integrate(tw, c_centred, win.t_begin, win.t_end, [&](double x) { return std::cos(alpha.phase(x)); });
  win.fourier = derivatives_of(f0, f1, f2, m);
  return win;
}

}  // namespace

namespace {

HarmonicResult fit_impl(std::span<const double> t, std::span<const double> c, const HarmonicMotion& m,
                        const HarmonicOptions& o, const std::string& who, std::string coefficient) {
  check_motion(m, o, who);
  if (t.size() != c.size()) throw InputError(who + ": time and coefficient have different lengths");
  if (t.size() < 2) throw InputError(who + ": fewer than two samples");
  const double T = m.period();
  // Whole periods [t0 + jT, t0 + (j+1)T] inside the samples, j ≥ 0 (the motion starts at t0).
  const double eps = 1e-9;
  const int j_first = std::max(0, static_cast<int>(std::ceil((t.front() - m.t0) / T - eps)));
  const int j_end = static_cast<int>(std::floor((t.back() - m.t0) / T + eps));
  const int n_whole = std::max(0, j_end - j_first);
  int n_use = n_whole - o.skip_periods;
  if (o.max_periods > 0) n_use = std::min(n_use, o.max_periods);
  if (n_use < 1) {
    std::ostringstream msg;
    msg << who << ": the history (t = " << t.front() << " .. " << t.back() << ") holds " << n_whole
        << " whole period(s) of T = " << T << " (k = " << m.reduced_frequency << ", M = " << m.mach
        << "); skip_periods = " << o.skip_periods << " leaves none to fit";
    throw InputError(msg.str());
  }
  HarmonicResult res;
  res.coefficient = std::move(coefficient);
  res.motion = m;
  const int first = j_first + o.skip_periods;
  res.all = fit_window(t, c, m, first, n_use);
  for (int j = first; j < first + n_use; ++j) res.periods.push_back(fit_window(t, c, m, j, 1));
  return res;
}

}  // namespace

HarmonicResult fit_harmonic(std::span<const double> t, std::span<const double> c, const HarmonicMotion& motion,
                            const HarmonicOptions& options) {
  return fit_impl(t, c, motion, options, "harmonic fit", "");
}

HarmonicResult fit_harmonic(const LoadHistory& history, std::string_view coefficient, const HarmonicMotion& motion,
                            const HarmonicOptions& options) {
  const std::string who = detail::where(history.source) + "harmonic fit of '" + std::string(coefficient) + "'";
  check_motion(motion, options, who);
  const auto& t = history.column("time");
  const auto& c = history.column(coefficient);
  if (options.alpha_check >= 0.0) {
    // The history must follow the motion the caller says it is (a wrong k or M would
    // silently scale every derivative).
    const auto& alpha = history.column("alpha_deg");
    const kinematics::AngleSchedule prescribed = motion.alpha_deg();
    double worst = 0.0, t_worst = 0.0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (t[i] < motion.t0) continue;
      const double a = prescribed.value(t[i]);
      if (std::abs(alpha[i] - a) > worst) {
        worst = std::abs(alpha[i] - a);
        t_worst = t[i];
      }
    }
    if (worst > options.alpha_check * motion.amplitude_deg) {
      std::ostringstream msg;
      msg << who << ": alpha_deg departs from alpha0 + amplitude sin(2kM (t - t0)) (alpha0 = "
          << motion.alpha0_deg << ", amplitude = " << motion.amplitude_deg << ", k = " << motion.reduced_frequency
          << ", M = " << motion.mach << ") by " << worst << " deg at t = " << t_worst
          << ": the history is not this motion";
      throw CheckError(msg.str());
    }
  }
  return fit_impl(t, c, motion, options, who, std::string(coefficient));
}

}  // namespace dynstab::postproc
