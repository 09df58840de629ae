// Explicit time integrators, kept apart from the residual: they see only a callable
// L(u, t) → dU/dt (STYLE §9), so implicit dual time stepping can be added beside them.
//
//   euler    u¹ = u⁰ + Δt L(u⁰)                                  (the paper's scheme)
//   ssp_rk2  u¹ = u⁰ + Δt L(u⁰);  u = ½u⁰ + ½(u¹ + Δt L(u¹))      (Shu–Osher, SSP)
//   ssp_rk3  u¹ = u⁰ + Δt L(u⁰);  u² = ¾u⁰ + ¼(u¹ + Δt L(u¹));
//            u = ⅓u⁰ + ⅔(u² + Δt L(u²))                          (Shu–Osher, SSP)
// The first stage's L(u⁰) is evaluated by the caller, who needs its wave speeds to choose
// Δt (CFL), and is passed in. Stage times: t, t + Δt (RK2, RK3), t + Δt/2 (RK3).
// Δt is global (time-accurate) or per cell (local time stepping to a steady state).
#pragma once

#include <functional>
#include <span>
#include <string_view>

#include "dynstab/solver/state.hpp"

namespace dynstab::solver {

enum class TimeScheme { euler, ssp_rk2, ssp_rk3 };
inline constexpr std::string_view time_scheme_names[] = {"euler", "ssp_rk2", "ssp_rk3"};
inline std::string_view time_scheme_name(TimeScheme t) { return time_scheme_names[static_cast<int>(t)]; }

/// dudt = L(u, t). Throws what the residual throws (BadStateError).
using RhsFunction = std::function<void(const State& u, double t, State& dudt)>;

/// Δt of one step: `global` everywhere, or per cell when `local` is not empty.
struct StepSize {
  double global = 0.0;
  std::span<const double> local;  // [n_cells] when local time stepping
  double at(index_t i) const { return local.empty() ? global : local[static_cast<std::size_t>(i)]; }
};

class TimeIntegrator {
 public:
  explicit TimeIntegrator(TimeScheme scheme) : scheme_(scheme) {}

  TimeScheme scheme() const { return scheme_; }
  int n_stages() const { return static_cast<int>(scheme_) + 1; }

  /// Advances u from t to t + Δt. On entry dudt = L(u, t); on exit dudt holds the last
  /// stage's derivative (not L at the new state). On a throw from rhs, u is restored to its
  /// value on entry (the last good state) before the error propagates.
  void step(State& u, double t, const StepSize& dt, State& dudt, const RhsFunction& rhs);

  std::size_t memory_bytes() const { return u0_.memory_bytes(); }

 private:
  TimeScheme scheme_;
  State u0_;  // the state at the start of the step (RK), or the backup (Euler)
};

}  // namespace dynstab::solver
