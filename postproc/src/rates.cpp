// Constant-rate motions and static runs.
//
// CPRM (Eqs. 3.10–3.13): C(α; q*) = C0 + Cα α + (Cq + Cα̇) q*, read at the same α in two
// runs: Cq + Cα̇ = (C1 − C2)/(q1* − q2*); with one run and a static curve, q2* = 0.
// CRRM (Eqs. 3.14–3.17): Cl = Cl0 + Clp p*, Cl averaged over whole roll periods after the
// transient: Clp = (C̄l2 − C̄l1)/(p2* − p1*), or C̄l/p* since Cl0 = 0 by roll symmetry.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "dynstab/errors.hpp"
#include "dynstab/postproc.hpp"
#include "signal.hpp"

namespace dynstab::postproc {

using detail::deg;

// ---- CPRM ------------------------------------------------------------------------------

CprmPoint cprm_point(const LoadHistory& history, std::string_view coefficient, double alpha_deg,
                     const CprmOptions& options) {
  const std::string who = detail::where(history.source) + "CPRM '" + std::string(coefficient) + "'";
  if (!(options.tangent_half_width_deg > 0.0)) throw InputError(who + ": tangent_half_width_deg must be > 0");
  const auto& t = history.column("time");
  const auto& a = history.column("alpha_deg");
  const auto& c = history.column(coefficient);
  const auto& q = history.column("q_star");

  // 1. The one interval where alpha_deg crosses the target.
  std::vector<std::size_t> hits;
  for (std::size_t i = 0; i + 1 < a.size(); ++i) {
    const double lo = std::min(a[i], a[i + 1]), hi = std::max(a[i], a[i + 1]);
    if (lo == hi || alpha_deg < lo || alpha_deg > hi) continue;
    if (alpha_deg == a[i] && i > 0 && !hits.empty() && hits.back() == i - 1) continue;  // on a sample
    hits.push_back(i);
  }
  // A run that ends (or starts) within one step of the target, e.g. the last step just
  // short of alpha_end: extrapolate the end interval by at most one step.
  if (hits.empty() && a.size() >= 2) {
    const std::size_t n = a.size();
    auto within_one_step = [&](std::size_t i0, std::size_t i1) {  // beyond a[i1], away from a[i0]
      const double step = a[i1] - a[i0];
      const double over = alpha_deg - a[i1];
      return step != 0.0 && over * step > 0.0 && std::abs(over) <= std::abs(step);
    };
    if (within_one_step(n - 2, n - 1)) hits.push_back(n - 2);
    else if (within_one_step(1, 0)) hits.push_back(0);
  }
  if (hits.empty()) {
    const auto [mn, mx] = std::minmax_element(a.begin(), a.end());
    std::ostringstream msg;
    msg << who << ": alpha_deg spans " << *mn << " .. " << *mx << " and never reaches the target "
        << alpha_deg << " deg";
    throw InputError(msg.str());
  }
  if (hits.size() > 1) {
    throw InputError(who + ": alpha_deg crosses the target " + detail::format_number(alpha_deg) + " deg " +
                     std::to_string(hits.size()) + " times; a constant-rate run crosses it once");
  }
  const std::size_t i = hits.front();
  const double s = (alpha_deg - a[i]) / (a[i + 1] - a[i]);
  CprmPoint p;
  p.alpha_deg = alpha_deg;
  p.value = c[i] + s * (c[i + 1] - c[i]);
  p.q_star = q[i] + s * (q[i + 1] - q[i]);
  p.time = t[i] + s * (t[i + 1] - t[i]);

  // 2. Tangent: least-squares line C(α) over the samples within ±half width (per rad).
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t j = 0; j < a.size(); ++j) {
    if (std::abs(a[j] - alpha_deg) > options.tangent_half_width_deg) continue;
    const double x = (a[j] - alpha_deg) * deg;
    n += 1;
    sx += x;
    sy += c[j];
    sxx += x * x;
    sxy += x * c[j];
  }
  const double den = n * sxx - sx * sx;
  if (n >= 2 && den > 0.0) {
    p.slope = (n * sxy - sx * sy) / den;
    if (options.smooth) p.value = (sy - p.slope * sx) / n;  // the line at x = 0 (the target)
  } else {
    if (options.smooth) throw InputError(who + ": fewer than two samples within tangent_half_width_deg");
    p.slope = (c[i + 1] - c[i]) / ((a[i + 1] - a[i]) * deg);
  }
  return p;
}

double cprm_damping(const CprmPoint& run1, const CprmPoint& run2) {
  if (std::abs(run1.alpha_deg - run2.alpha_deg) > 1e-9 * std::max(1.0, std::abs(run1.alpha_deg))) {
    throw InputError("CPRM: the two runs are read at different angles (" + detail::format_number(run1.alpha_deg) +
                     " and " + detail::format_number(run2.alpha_deg) + " deg)");
  }
  if (run1.q_star == run2.q_star) {
    throw InputError("CPRM: the two runs have the same q* = " + detail::format_number(run1.q_star) +
                     "; Eq. 3.13 needs two different rates");
  }
  return (run1.value - run2.value) / (run1.q_star - run2.q_star);  // Eq. 3.13
}

double StaticCurve::at(double alpha) const {
  if (alpha_deg.size() != value.size() || alpha_deg.empty()) {
    throw InputError("static curve: alpha_deg and value must be non-empty and of equal length");
  }
  for (std::size_t i = 1; i < alpha_deg.size(); ++i) {
    if (!(alpha_deg[i] > alpha_deg[i - 1])) throw InputError("static curve: alpha_deg must increase strictly");
  }
  const double tol = 1e-12 * std::max(1.0, std::abs(alpha));
  if (alpha < alpha_deg.front() - tol || alpha > alpha_deg.back() + tol) {
    throw InputError("static curve: alpha " + detail::format_number(alpha) + " deg is outside " +
                     detail::format_number(alpha_deg.front()) + " .. " + detail::format_number(alpha_deg.back()));
  }
  if (alpha_deg.size() == 1) return value.front();
  return detail::interpolate(alpha_deg, value, alpha);
}

double cprm_damping(const CprmPoint& run, const StaticCurve& static_curve) {
  if (run.q_star == 0.0) throw InputError("CPRM: the run has q* = 0");
  return (run.value - static_curve.at(run.alpha_deg)) / run.q_star;  // Eq. 3.11, q2* = 0
}

// ---- CRRM ------------------------------------------------------------------------------

RollWindow parse_roll_window(std::string_view name) {
  if (name == "fin_passages") return RollWindow::fin_passages;
  if (name == "revolutions") return RollWindow::revolutions;
  if (name == "after_angle") return RollWindow::after_angle;
  throw InputError("roll window '" + std::string(name) + "': expected fin_passages, revolutions or after_angle");
}

std::string_view to_string(RollWindow window) {
  switch (window) {
    case RollWindow::fin_passages: return "fin_passages";
    case RollWindow::revolutions: return "revolutions";
    case RollWindow::after_angle: return "after_angle";
  }
  return "?";
}

RollAverage roll_average(const LoadHistory& history, std::string_view coefficient, const RollOptions& options) {
  const std::string who = detail::where(history.source) + "CRRM '" + std::string(coefficient) + "'";
  const auto& t = history.column("time");
  const auto& phi_raw = history.column("phi_deg");
  const auto& c = history.column(coefficient);
  const auto& p = history.column("p_star");
  if (options.skip_periods < 0) throw InputError(who + ": skip_periods must be >= 0");
  if (options.window == RollWindow::fin_passages && options.n_fins < 1) throw InputError(who + ": n_fins must be >= 1");
  if (options.skip_deg < 0.0) throw InputError(who + ": skip_deg must be >= 0");

  // 1. Roll angle travelled, made increasing (p* may be negative); it must be monotonic.
  const double sign = phi_raw.back() >= phi_raw.front() ? 1.0 : -1.0;
  std::vector<double> phi(phi_raw.size());
  for (std::size_t i = 0; i < phi.size(); ++i) phi[i] = sign * (phi_raw[i] - phi_raw.front());
  for (std::size_t i = 1; i < phi.size(); ++i) {
    if (phi[i] < phi[i - 1]) {
      throw InputError(who + ": phi_deg is not monotonic (row " + std::to_string(i + 1) +
                       "); a constant-roll-rate history rolls one way");
    }
  }
  const double travel = phi.back();
  if (!(travel > 0.0)) throw InputError(who + ": phi_deg does not change: the history does not roll");
  auto time_at = [&](double angle) { return detail::interpolate(phi, t, angle); };

  // 2. The window: whole periods of roll angle after the skipped ones, or after an angle.
  RollAverage r;
  r.coefficient = std::string(coefficient);
  std::vector<std::pair<double, double>> periods;  // roll-angle bounds
  if (options.window == RollWindow::after_angle) {
    if (!(options.skip_deg < travel)) {
      throw InputError(who + ": the history rolls " + detail::format_number(travel) + " deg, not more than skip_deg = " +
                       detail::format_number(options.skip_deg));
    }
    periods.push_back({options.skip_deg, travel});
  } else {
    const double P = options.window == RollWindow::revolutions ? 360.0 : 360.0 / options.n_fins;
    const int n_whole = static_cast<int>(std::floor(travel / P + 1e-9));
    if (n_whole - options.skip_periods < 1) {
      std::ostringstream msg;
      msg << who << ": the history rolls " << travel << " deg, " << n_whole << " whole period(s) of " << P
          << " deg; skip_periods = " << options.skip_periods
          << " leaves none (at alpha = 0 use the after_angle window)";
      throw InputError(msg.str());
    }
    for (int j = options.skip_periods; j < n_whole; ++j) periods.push_back({j * P, std::min((j + 1) * P, travel)});
  }

  // 3. Time averages (= roll-angle averages at constant p*), trapezoidal.
  auto average = [&](const std::vector<double>& f, double phi_a, double phi_b) {
    const double ta = time_at(phi_a), tb = time_at(phi_b);
    return detail::integrate(t, f, ta, tb, [](double) { return 1.0; }) / (tb - ta);
  };
  for (const auto& [a, b] : periods) r.per_period.push_back(average(c, a, b));
  const double a0 = periods.front().first, b0 = periods.back().second;
  r.mean = average(c, a0, b0);
  r.p_star = average(p, a0, b0);
  r.phi_begin_deg = phi_raw.front() + sign * a0;
  r.phi_end_deg = phi_raw.front() + sign * b0;
  return r;
}

double crrm_damping(const RollAverage& run1, const RollAverage& run2) {
  if (run1.p_star == run2.p_star) {
    throw InputError("CRRM: the two runs have the same p* = " + detail::format_number(run1.p_star) +
                     "; Eq. 3.16 needs two different rates");
  }
  return (run2.mean - run1.mean) / (run2.p_star - run1.p_star);  // Eq. 3.16
}

double crrm_damping(const RollAverage& run) {
  if (run.p_star == 0.0) throw InputError("CRRM: the run has p* = 0");
  return run.mean / run.p_star;  // Eq. 3.17
}

// ---- Static ----------------------------------------------------------------------------

double static_value(const LoadHistory& history, std::string_view coefficient, int n_last) {
  const auto& c = history.column(coefficient);
  if (n_last < 1 || static_cast<std::size_t>(n_last) > c.size()) {
    throw InputError(detail::where(history.source) + "static value: n_last = " + std::to_string(n_last) +
                     " must be in 1.." + std::to_string(c.size()));
  }
  double sum = 0.0;
  for (std::size_t i = c.size() - static_cast<std::size_t>(n_last); i < c.size(); ++i) sum += c[i];
  return sum / n_last;
}

double static_slope(const LoadHistory& run1, const LoadHistory& run2, std::string_view coefficient, int n_last) {
  const double a1 = static_value(run1, "alpha_deg", n_last), a2 = static_value(run2, "alpha_deg", n_last);
  if (a1 == a2) {
    throw InputError("static slope of '" + std::string(coefficient) + "': " + run1.source + " and " + run2.source +
                     " are at the same alpha_deg = " + detail::format_number(a1));
  }
  return (static_value(run2, coefficient, n_last) - static_value(run1, coefficient, n_last)) / ((a2 - a1) * deg);
}

}  // namespace dynstab::postproc
