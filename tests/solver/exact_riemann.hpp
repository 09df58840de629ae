// Exact solution of the 1-D Riemann problem of the Euler equations for an ideal gas
// (Toro, "Riemann Solvers and Numerical Methods for Fluid Dynamics", 3rd ed., §4.2–4.5),
// written independently of the solver as the reference of the shock-tube test.
#pragma once

#include <algorithm>
#include <cmath>

namespace dynstab::solver::testing {

struct State1D {
  double rho, u, p;
};

class ExactRiemann {
 public:
  ExactRiemann(State1D left, State1D right, double gamma) : l_(left), r_(right), g_(gamma) {
    cl_ = std::sqrt(g_ * l_.p / l_.rho);
    cr_ = std::sqrt(g_ * r_.p / r_.rho);
    // Newton iteration on f(p) = f_L(p) + f_R(p) + Δu = 0 (Toro Eq. 4.5), two-rarefaction guess.
    const double z = (g_ - 1) / (2 * g_);
    double p = std::pow((cl_ + cr_ - 0.5 * (g_ - 1) * (r_.u - l_.u)) /
                            (cl_ / std::pow(l_.p, z) + cr_ / std::pow(r_.p, z)),
                        1 / z);
    for (int it = 0; it < 100; ++it) {
      double fl, dfl, fr, dfr;
      side(p, l_, cl_, fl, dfl);
      side(p, r_, cr_, fr, dfr);
      const double dp = (fl + fr + r_.u - l_.u) / (dfl + dfr);
      p = std::max(1e-12, p - dp);
      if (std::abs(dp) < 1e-15 * p) break;
    }
    double fl, dfl, fr, dfr;
    side(p, l_, cl_, fl, dfl);
    side(p, r_, cr_, fr, dfr);
    ps_ = p;
    us_ = 0.5 * (l_.u + r_.u) + 0.5 * (fr - fl);
  }

  double p_star() const { return ps_; }
  double u_star() const { return us_; }

  /// The solution at similarity coordinate s = (x − x0)/t (Toro §4.5, sampling).
  State1D sample(double s) const {
    const double g = g_;
    if (s <= us_) {  // left of the contact
      if (ps_ > l_.p) {  // left shock
        const double sl = l_.u - cl_ * std::sqrt((g + 1) / (2 * g) * ps_ / l_.p + (g - 1) / (2 * g));
        if (s <= sl) return l_;
        const double q = ps_ / l_.p, k = (g - 1) / (g + 1);
        return {l_.rho * (q + k) / (k * q + 1), us_, ps_};
      }
      const double shl = l_.u - cl_;  // left rarefaction
      const double csl = cl_ * std::pow(ps_ / l_.p, (g - 1) / (2 * g));
      const double stl = us_ - csl;
      if (s <= shl) return l_;
      if (s >= stl) return {l_.rho * std::pow(ps_ / l_.p, 1 / g), us_, ps_};
      const double c = 2 / (g + 1) * (cl_ + (g - 1) / 2 * (l_.u - s));
      const double u = 2 / (g + 1) * (cl_ + (g - 1) / 2 * l_.u + s);
      const double rho = l_.rho * std::pow(c / cl_, 2 / (g - 1));
      return {rho, u, l_.p * std::pow(c / cl_, 2 * g / (g - 1))};
    }
    if (ps_ > r_.p) {  // right shock
      const double sr = r_.u + cr_ * std::sqrt((g + 1) / (2 * g) * ps_ / r_.p + (g - 1) / (2 * g));
      if (s >= sr) return r_;
      const double q = ps_ / r_.p, k = (g - 1) / (g + 1);
      return {r_.rho * (q + k) / (k * q + 1), us_, ps_};
    }
    const double shr = r_.u + cr_;  // right rarefaction
    const double csr = cr_ * std::pow(ps_ / r_.p, (g - 1) / (2 * g));
    const double str = us_ + csr;
    if (s >= shr) return r_;
    if (s <= str) return {r_.rho * std::pow(ps_ / r_.p, 1 / g), us_, ps_};
    const double c = 2 / (g + 1) * (cr_ - (g - 1) / 2 * (r_.u - s));
    const double u = 2 / (g + 1) * (-cr_ + (g - 1) / 2 * r_.u + s);
    const double rho = r_.rho * std::pow(c / cr_, 2 / (g - 1));
    return {rho, u, r_.p * std::pow(c / cr_, 2 * g / (g - 1))};
  }

 private:
  // Toro Eqs. 4.6–4.7 and their derivatives.
  void side(double p, const State1D& k, double c, double& f, double& df) const {
    const double g = g_;
    if (p > k.p) {
      const double a = 2 / ((g + 1) * k.rho), b = (g - 1) / (g + 1) * k.p;
      const double q = std::sqrt(a / (p + b));
      f = (p - k.p) * q;
      df = q * (1 - 0.5 * (p - k.p) / (b + p));
    } else {
      f = 2 * c / (g - 1) * (std::pow(p / k.p, (g - 1) / (2 * g)) - 1);
      df = 1 / (k.rho * c) * std::pow(p / k.p, -(g + 1) / (2 * g));
    }
  }

  State1D l_, r_;
  double g_, cl_, cr_, ps_ = 0, us_ = 0;
};

}  // namespace dynstab::solver::testing
