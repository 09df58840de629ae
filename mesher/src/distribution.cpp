// One-dimensional distributions (see distribution.hpp).
#include "distribution.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "dynstab/errors.hpp"

namespace dynstab::mesher::detail {

namespace {

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// Root of a monotone f on [lo, hi] by bisection (f(lo) and f(hi) of opposite signs).
template <class F>
double bisect(F f, double lo, double hi) {
  const bool rising = f(hi) > f(lo);
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    if ((f(mid) > 0) == rising) hi = mid;
    else lo = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

double Distribution::operator()(double xi) const {
  xi = std::clamp(xi, 0.0, 1.0);
  switch (kind) {
    case Kind::uniform:
      return length * xi;
    case Kind::geometric: {
      const double t = from_end ? 1.0 - xi : xi;
      const double lg = std::log(g);
      double s;
      if (std::abs(lg) < 1e-14) s = length * t;
      else s = a * std::expm1(n_design * t * lg) / std::expm1(lg);
      return from_end ? length - s : s;
    }
    case Kind::vinokur: {
      double u;
      if (branch > 0) u = 0.5 * (1.0 + std::tanh(dy * (xi - 0.5)) / std::tanh(0.5 * dy));
      else if (branch < 0) u = 0.5 * (1.0 + std::tan(dy * (xi - 0.5)) / std::tan(0.5 * dy));
      else u = xi;
      return length * u / (A + (1.0 - A) * u);
    }
  }
  return 0.0;
}

std::vector<double> Distribution::sample(int n) const {
  std::vector<double> p(static_cast<std::size_t>(n) + 1);
  for (int i = 0; i <= n; ++i) p[static_cast<std::size_t>(i)] = (*this)(static_cast<double>(i) / n);
  p.front() = 0.0;
  p.back() = length;
  return p;
}

Distribution make_uniform(double length) {
  Distribution d;
  d.kind = Distribution::Kind::uniform;
  d.length = length;
  return d;
}

Distribution make_geometric(double length, int n_design, double spacing, bool from_end) {
  Distribution d;
  d.kind = Distribution::Kind::geometric;
  d.length = length;
  d.n_design = n_design;
  d.from_end = from_end;
  d.a = spacing;
  const double q = length / spacing;  // Σ_{i<N} g^i = q
  const double n = n_design;
  if (std::abs(q - n) < 1e-12 * n) {
    d.g = 1.0;
    return d;
  }
  // f(lg) = (e^{N lg} − 1)/(e^{lg} − 1) − q, increasing in lg.
  auto f = [&](double lg) {
    if (std::abs(lg) < 1e-14) return n - q;
    return std::expm1(n * lg) / std::expm1(lg) - q;
  };
  double lo = -1.0, hi = 1.0;
  if (q > n) {
    lo = 0.0;
    while (f(hi) < 0 && hi < 700.0 / n + 1.0) hi *= 2.0;
  } else {
    hi = 0.0;
    lo = -1.0;
    while (f(lo) > 0 && lo > -700.0) lo *= 2.0;
  }
  d.g = std::exp(bisect(f, lo, hi));
  return d;
}

Distribution make_vinokur(double length, int n_design, double first, double last) {
  Distribution d;
  d.kind = Distribution::Kind::vinokur;
  d.length = length;
  d.n_design = n_design;
  const double s0 = length / (n_design * first), s1 = length / (n_design * last);
  d.A = std::sqrt(s0 / s1);
  const double B = std::sqrt(s0 * s1);
  if (B > 1.0 + 1e-6) {
    d.branch = 1;
    d.dy = bisect([B](double y) { return std::sinh(y) / y - B; }, 1e-9, 60.0);
  } else if (B < 1.0 - 1e-6) {
    d.branch = -1;
    d.dy = bisect([B](double y) { return std::sin(y) / y - B; }, 1e-9, 3.141592653589793 - 1e-12);
  } else {
    d.branch = 0;
  }
  return d;
}

double max_ratio(const std::vector<double>& p) {
  double r = 1.0;
  for (std::size_t i = 2; i < p.size(); ++i) {
    const double a = p[i - 1] - p[i - 2], b = p[i] - p[i - 1];
    r = std::max(r, std::max(a / b, b / a));
  }
  return r;
}

Distribution design_edge(const EdgeSpec& s, double max_growth, int factor, int& unit_out) {
  auto check_fits = [&](double spacing, const std::string& key) {
    if (spacing > 0 && !(spacing < s.length))
      throw InputError("mesh." + key + " = " + num(spacing) + " D is larger than the block edge it starts (" +
                       s.name + ", " + num(s.length) + " D long); expected a smaller spacing");
  };
  check_fits(s.first, s.first_key);
  check_fits(s.last, s.last_key);
  if (s.first > 0 && s.last > 0 && !(s.first + s.last < s.length))
    throw InputError("mesh." + s.first_key + " + mesh." + s.last_key + " = " + num(s.first + s.last) +
                     " D do not fit the " + s.name + " edge (" + num(s.length) + " D long)");
  const double tol = 1.0 + 1e-9;
  for (int u = std::max(1, s.min_unit); u <= 4000; ++u) {
    const int n = factor * u;
    Distribution d;
    if (s.first > 0 && s.last > 0) d = make_vinokur(s.length, n, s.first, s.last);
    else if (s.first > 0) d = make_geometric(s.length, n, s.first, false);
    else if (s.last > 0) d = make_geometric(s.length, n, s.last, true);
    else d = make_uniform(s.length);
    const std::vector<double> p = d.sample(n);
    if (max_ratio(p) > max_growth * tol) continue;
    const double d0 = p[1] - p[0], d1 = p[n] - p[n - 1];
    if (s.first > 0 && (d0 > s.first * max_growth * tol || d0 * max_growth * tol < s.first)) continue;
    if (s.last > 0 && (d1 > s.last * max_growth * tol || d1 * max_growth * tol < s.last)) continue;
    if (s.max_spacing > 0) {
      double big = 0.0;
      for (int i = 0; i < n; ++i) big = std::max(big, p[static_cast<std::size_t>(i) + 1] - p[static_cast<std::size_t>(i)]);
      if (big > s.max_spacing * tol) continue;
    }
    unit_out = u;
    return d;
  }
  throw InputError("no cell count up to " + std::to_string(4000 * factor) + " along the " + s.name + " edge meets mesh.max_growth = " +
                   num(max_growth) + (s.first > 0 ? " with mesh." + s.first_key + " = " + num(s.first) : std::string()) +
                   (s.last > 0 ? " and mesh." + s.last_key + " = " + num(s.last) : std::string()) +
                   "; expected a larger max_growth or spacings closer to each other");
}

}  // namespace dynstab::mesher::detail
