// A minimal time loop for the verification tests (the solver's drivers add outputs,
// convergence checks and restarts on top of the same calls).
#pragma once

#include <functional>

#include "dynstab/solver/residual.hpp"
#include "dynstab/solver/time_integrator.hpp"

namespace dynstab::solver::testing {

struct RunResult {
  int steps = 0;
  double time = 0.0;
};

/// Advances u by `steps` steps (or until t_end > 0 is reached, the last step shortened) at
/// Courant number cfl; frame(t) gives the mesh placement at time t. With `local`, Δt is per
/// cell (steady runs).
inline RunResult advance(Residual& residual, TimeScheme scheme, State& u, int steps, double cfl,
                         const std::function<RigidFrame(double)>& frame, double t_end = 0.0,
                         bool local = false) {
  TimeIntegrator integrator(scheme);
  State dudt(u.size());
  std::vector<double> dt_local;
  const RhsFunction rhs = [&](const State& s, double t, State& d) { residual.evaluate(s, frame(t), d); };
  RunResult r;
  for (int k = 0; k < steps || t_end > 0.0; ++k) {
    if (t_end > 0.0 && r.time >= t_end * (1 - 1e-14)) break;
    residual.evaluate(u, frame(r.time), dudt);
    StepSize dt;
    if (local) {
      residual.local_time_steps(cfl, dt_local);
      dt.local = dt_local;
    } else {
      dt.global = residual.time_step(cfl);
      if (t_end > 0.0) dt.global = std::min(dt.global, t_end - r.time);
    }
    integrator.step(u, r.time, dt, dudt, rhs);
    r.time += dt.global;
    ++r.steps;
  }
  return r;
}

}  // namespace dynstab::solver::testing
