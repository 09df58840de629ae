// Explicit SSP Runge–Kutta and forward Euler steps (dynstab/solver/time_integrator.hpp).
#include "dynstab/solver/time_integrator.hpp"

#include <limits>
#include <string>

namespace dynstab::solver {

namespace {

/// u ← a·u0 + b·(u + Δt·dudt) (a = 0: u ← u + Δt·dudt) for every cell; returns the lowest
/// index of a cell left with ρ ≤ 0 or p ≤ 0 (or not a number), +inf if none.
double combine(State& u, const State* u0, double a, double b, const StepSize& dt, const State& dudt,
               const Gas& gas) {
  const double gm1 = gas.gamma - 1.0;
  double* uv[5] = {u.rho.data(), u.mx.data(), u.my.data(), u.mz.data(), u.energy.data()};
  const double* dv[5] = {dudt.rho.data(), dudt.mx.data(), dudt.my.data(), dudt.mz.data(), dudt.energy.data()};
  const double* u0v[5] = {};
  if (u0) {
    u0v[0] = u0->rho.data(), u0v[1] = u0->mx.data(), u0v[2] = u0->my.data(), u0v[3] = u0->mz.data();
    u0v[4] = u0->energy.data();
  }
  return parallel_min(u.size(), [&](index_t i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const double h = dt.at(i);
    double x[5];
    for (int v = 0; v < 5; ++v) {
      const double x1 = uv[v][k] + h * dv[v][k];
      x[v] = a == 0.0 ? x1 : a * u0v[v][k] + b * x1;
      uv[v][k] = x[v];
    }
    const double p = gm1 * (x[4] - 0.5 * (x[1] * x[1] + x[2] * x[2] + x[3] * x[3]) / x[0]);
    return (x[0] > 0.0 && p > 0.0) ? std::numeric_limits<double>::infinity() : static_cast<double>(i);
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

BadStateError TimeIntegrator::bad_state(const State& u, index_t cell) const {
  const Primitive q = u.primitive(cell, gas_);
  const index_t named = cell_from_mesh_.empty() ? cell : cell_from_mesh_[static_cast<std::size_t>(cell)];
  return BadStateError("bad state in cell " + std::to_string(named) + " after the time step: density " +
                           std::to_string(q.rho) + ", pressure " + std::to_string(q.p),
                       named, q.rho, q.p);
}

void TimeIntegrator::step(State& u, double t, const StepSize& dt, State& dudt, const RhsFunction& rhs) {
  constexpr double none = std::numeric_limits<double>::infinity();
  if (scheme_ == TimeScheme::euler) {
    const double bad = combine(u, nullptr, 0.0, 1.0, dt, dudt, gas_);
    if (bad < none) {
      const BadStateError error = bad_state(u, static_cast<index_t>(bad));
      // Undo the update: u − Δt·L(u⁰) = u⁰ to round-off.
      std::vector<double> neg(dt.local.begin(), dt.local.end());
      for (double& h : neg) h = -h;
      const StepSize back{-dt.global, neg};
      combine(u, nullptr, 0.0, 1.0, back, dudt, gas_);
      throw error;
    }
    return;
  }
  copy(u0_, u);
  try {
    double bad = none;
    combine(u, nullptr, 0.0, 1.0, dt, dudt, gas_);  // a bad stage state is caught by rhs
    rhs(u, t + dt.global, dudt);
    if (scheme_ == TimeScheme::ssp_rk2) {
      bad = combine(u, &u0_, 0.5, 0.5, dt, dudt, gas_);
    } else {
      combine(u, &u0_, 0.75, 0.25, dt, dudt, gas_);
      rhs(u, t + 0.5 * dt.global, dudt);
      bad = combine(u, &u0_, 1.0 / 3.0, 2.0 / 3.0, dt, dudt, gas_);
    }
    if (bad < none) throw bad_state(u, static_cast<index_t>(bad));
  } catch (const BadStateError&) {
    copy(u, u0_);
    throw;
  }
}

}  // namespace dynstab::solver
