// Explicit SSP Runge–Kutta and forward Euler steps (dynstab/solver/time_integrator.hpp).
#include "dynstab/solver/time_integrator.hpp"

namespace dynstab::solver {

namespace {

/// u ← a·u0 + b·(u + Δt·dudt) for every variable and cell.
void combine(State& u, const State& u0, double a, double b, const StepSize& dt, const State& dudt) {
  const index_t n = u.size();
  auto uv = u.vars();
  auto u0v = u0.vars();
  auto dv = dudt.vars();
  parallel_for(n, [&](index_t i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const double h = dt.at(i);
    for (int v = 0; v < State::n_vars; ++v) {
      double& x = (*uv[static_cast<std::size_t>(v)])[k];
      const double x1 = x + h * (*dv[static_cast<std::size_t>(v)])[k];
      x = a == 0.0 ? x1 : a * (*u0v[static_cast<std::size_t>(v)])[k] + b * x1;
    }
  });
}

void copy(State& dst, const State& src) {
  if (dst.size() != src.size()) dst.resize(src.size());
  auto d = dst.vars();
  auto s = src.vars();
  parallel_for(src.size(), [&](index_t i) {
    for (int v = 0; v < State::n_vars; ++v)
      (*d[static_cast<std::size_t>(v)])[static_cast<std::size_t>(i)] = (*s[static_cast<std::size_t>(v)])[static_cast<std::size_t>(i)];
  });
}

}  // namespace

void TimeIntegrator::step(State& u, double t, const StepSize& dt, State& dudt, const RhsFunction& rhs) {
  copy(u0_, u);
  try {
    switch (scheme_) {
      case TimeScheme::euler:
        combine(u, u0_, 0.0, 1.0, dt, dudt);
        break;
      case TimeScheme::ssp_rk2:
        combine(u, u0_, 0.0, 1.0, dt, dudt);
        rhs(u, t + dt.global, dudt);
        combine(u, u0_, 0.5, 0.5, dt, dudt);
        break;
      case TimeScheme::ssp_rk3:
        combine(u, u0_, 0.0, 1.0, dt, dudt);
        rhs(u, t + dt.global, dudt);
        combine(u, u0_, 0.75, 0.25, dt, dudt);
        rhs(u, t + 0.5 * dt.global, dudt);
        combine(u, u0_, 1.0 / 3.0, 2.0 / 3.0, dt, dudt);
        break;
    }
  } catch (...) {
    copy(u, u0_);
    throw;
  }
}

}  // namespace dynstab::solver
