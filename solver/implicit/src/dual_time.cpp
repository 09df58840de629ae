// BDF2 dual time stepping (dynstab/implicit/dual_time.hpp).
#include "dynstab/implicit/dual_time.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dynstab/errors.hpp"

namespace dynstab::implicit {

namespace {

constexpr std::size_t sz(index_t i) { return static_cast<std::size_t>(i); }

void copy_state(solver::State& dst, const solver::State& src) {
  if (dst.size() != src.size()) dst.resize(src.size());
  for (int v = 0; v < solver::State::n_vars; ++v)
    std::copy(src.vars()[sz(v)]->begin(), src.vars()[sz(v)]->end(), dst.vars()[sz(v)]->begin());
}

}  // namespace

DualTimeIntegrator::DualTimeIntegrator(solver::Residual& residual, const solver::LoadReference& ref,
                                       DualTimeSettings settings)
    : residual_(residual), ref_(ref), settings_(settings),
      pseudo_(residual.mesh(), residual.free_stream().gas, settings.pseudo) {
  if (settings_.min_inner < 1 || settings_.max_inner < settings_.min_inner)
    throw InputError("implicit: dual time needs 1 <= min_inner <= max_inner, got " +
                     std::to_string(settings_.min_inner) + ", " + std::to_string(settings_.max_inner));
  if (!(settings_.inner_drop > 0.0 && settings_.inner_drop < 1.0))
    throw InputError("implicit: dual time inner_drop must be in (0, 1), got " + std::to_string(settings_.inner_drop));
}

std::size_t DualTimeIntegrator::memory_bytes() const {
  return pseudo_.memory_bytes() + un_.memory_bytes() + unm1_.memory_bytes();
}

void DualTimeIntegrator::start_from_steady(const solver::State& u) {
  copy_state(un_, u);
  copy_state(unm1_, u);
  levels_ = 2;
  dt_prev_ = 0.0;  // equal levels: any ratio gives the constant-step BDF2
}

void DualTimeIntegrator::start(const solver::State& u) {
  copy_state(un_, u);
  copy_state(unm1_, u);
  levels_ = 1;
  dt_prev_ = 0.0;
}

void DualTimeIntegrator::resume(const solver::State& u, const solver::State& u_previous, double dt_previous) {
  if (u.size() != residual_.mesh().n_cells || u_previous.size() != u.size())
    throw InputError("implicit: dual time resume: the time levels do not match the mesh");
  copy_state(un_, u);
  copy_state(unm1_, u_previous);
  levels_ = 2;
  dt_prev_ = dt_previous;
}

DualTimeStep DualTimeIntegrator::step(solver::State& u, double /*t*/, double dt, const solver::RigidFrame& frame) {
  if (levels_ == 0) throw InputError("implicit: dual time step before start()");
  if (!(dt > 0.0)) throw InputError("implicit: dual time step must be > 0, got " + std::to_string(dt));
  const index_t n = residual_.mesh().n_cells;
  if (u.size() != n) throw InputError("implicit: state does not match the mesh");
  // 1. Backward-difference coefficients (Δt ratio ρ = Δtₙ/Δtₙ₋₁; 1 after a steady start).
  double a0 = 1.0, a1 = -1.0, a2 = 0.0;
  const double ratio = dt_prev_ > 0.0 ? dt / dt_prev_ : 1.0;
  if (levels_ >= 2) {
    a0 = (1.0 + 2.0 * ratio) / (1.0 + ratio);
    a1 = -(1.0 + ratio);
    a2 = ratio * ratio / (1.0 + ratio);
  }
  // 2a. The density's rate of change over the last step, ‖ρⁿ − ρⁿ⁻¹‖/Δtₙ₋₁ (u = Uⁿ is the
  // scratch space; 0 after a steady start, where both levels are the same).
  double rate = 0.0;
  if (settings_.inner_rate_drop > 0.0 && levels_ >= 2 && dt_prev_ > 0.0) {
    const double inv_prev = 1.0 / dt_prev_;
    solver::parallel_for(n, [&](index_t c) {
      const std::size_t i = sz(c);
      u.rho[i] = (un_.rho[i] - unm1_.rho[i]) * inv_prev;
    });
    rate = settings_.pseudo.processes.whole_norms(u)[0];
    copy_state(u, un_);
  }
  // 2. Initial guess: Uⁿ, or the linear extrapolation Uⁿ + ρ(Uⁿ − Uⁿ⁻¹) when it is valid.
  if (settings_.extrapolate && levels_ >= 2 && dt_prev_ > 0.0) {
    const solver::Gas& gas = residual_.free_stream().gas;
    const double all_valid = solver::parallel_min(n, [&](index_t c) {
      const std::size_t i = sz(c);
      double x[5];
      for (int v = 0; v < 5; ++v) {
        const double a = (*un_.vars()[sz(v)])[i], b = (*unm1_.vars()[sz(v)])[i];
        x[v] = a + ratio * (a - b);
      }
      const double p = gas.pressure(x[0], x[1], x[2], x[3], x[4]);
      return (x[0] > 0.0 && p > 0.0) ? 1.0 : 0.0;
    });
    const solver::Processes& processes = settings_.pseudo.processes;
    if (processes ? processes.all(all_valid > 0.0) : all_valid > 0.0)  // every process the same guess
      solver::parallel_for(n, [&](index_t c) {
        const std::size_t i = sz(c);
        for (int v = 0; v < 5; ++v) {
          const double a = (*un_.vars()[sz(v)])[i], b = (*unm1_.vars()[sz(v)])[i];
          (*u.vars()[sz(v)])[i] = a + ratio * (a - b);
        }
      });
  }
  // 3. r*(U) = R(U; frame) − (a₀U + a₁Uⁿ + a₂Uⁿ⁻¹)/Δt.
  const double inv_dt = 1.0 / dt;
  const PseudoRhs rhs = [&](const solver::State& v, solver::State& r) {
    residual_.evaluate(v, frame, r);
    solver::parallel_for(n, [&](index_t c) {
      const std::size_t i = sz(c);
      for (int k = 0; k < 5; ++k) {
        const double d = a0 * (*v.vars()[sz(k)])[i] + a1 * (*un_.vars()[sz(k)])[i] + a2 * (*unm1_.vars()[sz(k)])[i];
        (*r.vars()[sz(k)])[i] -= d * inv_dt;
      }
    });
  };
  // 4. Pseudo-time iterations with the extra diagonal a₀/Δt, the CFL ramp restarted.
  DualTimeStep out;
  pseudo_.set_cfl(settings_.pseudo.cfl_start);
  double r0 = 0.0;
  solver::Coefficients last{};
  try {
    for (int k = 1; k <= settings_.max_inner; ++k) {
      const auto norms = pseudo_.iterate(u, frame, rhs, a0 * inv_dt);
      if (k == 1) r0 = norms[0];
      out.residual_drop = r0 > 0.0 ? norms[0] / r0 : 0.0;
      out.loads = settings_.pseudo.processes.whole_loads(residual_.mesh(), u, residual_.free_stream(), ref_);
      const solver::Coefficients& c = out.loads.total.coefficients;
      out.loads_change = 0.0;
      for (std::size_t j = 0; j < c.size(); ++j)
        if (settings_.loads_watched[j]) out.loads_change = std::max(out.loads_change, std::abs(c[j] - last[j]));
      if (k == 1) out.loads_change = std::numeric_limits<double>::infinity();
      last = c;
      out.inner_iterations = k;
      const bool small = out.residual_drop <= settings_.inner_drop || norms[0] <= settings_.inner_floor ||
                         norms[0] <= settings_.inner_rate_drop * rate;
      if (k >= settings_.min_inner && small && out.loads_change <= settings_.loads_tolerance) {
        out.converged = true;
        break;
      }
    }
  } catch (...) {
    copy_state(u, un_);
    throw;
  }
  // 5. Shift the time levels.
  std::swap(unm1_, un_);
  copy_state(un_, u);
  dt_prev_ = dt;
  levels_ = 2;
  ++steps_;
  inner_total_ += out.inner_iterations;
  return out;
}

double physical_time_step(double duration, double period, double steps_per_period, long* n_steps) {
  if (!(duration > 0.0) || !(period > 0.0) || !(steps_per_period > 0.0))
    throw InputError("implicit: physical time step needs duration, period and steps per period > 0");
  const double dt0 = period / steps_per_period;
  const long n = std::max(1L, static_cast<long>(std::ceil(duration / dt0 * (1.0 - 1e-12))));
  if (n_steps) *n_steps = n;
  return duration / static_cast<double>(n);
}

}  // namespace dynstab::implicit
