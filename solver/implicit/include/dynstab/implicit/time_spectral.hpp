// Time-spectral (harmonic balance) solution of a periodic motion (Gopinath &
// Jameson, AIAA 2005-1220): the periodic response of period T is represented by N (odd)
// instances t_n = nT/N, coupled by the spectral time derivative
//   dU/dt (t_n) ≈ Σ_m d_nm U_m,   d_nm = (π/T)(−1)^(n−m) / sin(π(n−m)/N) (n ≠ m), d_nn = 0,
// exact for the harmonics |k| ≤ K = (N − 1)/2. Each instance has the mesh placed by the
// motion at t_n (RigidFrame: R, ω_body, the CG), and the momentum in inertial axes, so with
// constant volumes the time-accurate equations dU/dt = R(U; frame(t)) become N steady ones
//   r_n = R(U_n; frame(t_n)) − Σ_m d_nm U_m = 0,
// driven to zero by the implicit pseudo-time iterations of dynstab/implicit/steady.hpp,
// instance after instance (the others' latest states in the coupling, Gauss–Seidel in n).
// Preconditioning: the coupling has imaginary eigenvalues iωk up to ωK; taken explicitly
// it needs its spectral radius on the diagonal, a = ωK (ω = 2π/T), for the iterations to
// converge at large pseudo-time steps (Sicot, Puigt & Montagnac, AIAA J. 46(2), 2008).
// For harmonic pitch α = α0 + αA sin ωt the first harmonic of Cm over the instances gives
//   Cm ≈ Cm0 + Cmα αA sin ωt + (Cmq + Cmα̇) k αA cos ωt   (q* = kαA cos ωt, paper Eq. 3.9).
#pragma once

#include <functional>
#include <vector>

#include "dynstab/implicit/steady.hpp"
#include "dynstab/kinematics.hpp"

namespace dynstab::implicit {

struct TimeSpectralSettings {
  int instances = 5;          // N, odd, ≥ 3
  SteadySettings iterations;  // pseudo-time settings and convergence, applied to all
                              // instances (residual: L2 over every instance; loads: the
                              // largest window spread of any instance)
  double preconditioning = 1.0;  // factor on the diagonal ωK (0: none)
};

struct TimeSpectralResult {
  std::vector<double> times;                     // t_n = nT/N [N]
  std::vector<solver::Coefficients> coefficients;  // loads of each instance [N]
  int iterations = 0;        // sweeps over all instances (a resumed solve: also those before)
  bool converged = false;
  double residual_drop = 1.0;
  double loads_change = 0.0;
  double wall_s = 0.0;
};

/// The mesh placement at time t.
using FrameAtTime = std::function<solver::RigidFrame(double t)>;

/// d_nm [N × N, row-major] of the header, for odd N ≥ 3 and period T > 0.
std::vector<double> spectral_derivative_matrix(int n, double period);

/// Solves for the N instances (in place; empty: each starts from `start`). Loads about ref.
/// `resume` (steady.hpp): continue from a progress with the instances it was saved with,
/// and be told of the progress after each iteration (one loads window per instance).
TimeSpectralResult solve_time_spectral(solver::Residual& residual, std::vector<solver::State>& instances,
                                       const solver::State& start, double period, const FrameAtTime& frame_at,
                                       const solver::LoadReference& ref, const TimeSpectralSettings& settings,
                                       const std::function<void(const SteadyIteration&)>& on_iteration = {},
                                       const PseudoTimeResume& resume = {});

/// Cmα and Cmq + Cmα̇ of harmonic pitch (amplitude αA in rad, reduced frequency k) from the
/// first harmonic of Cm over the instances t_n = nT/N (kinematics::first_harmonic):
/// in_phase/αA and out_of_phase/(kαA).
struct PitchDerivatives {
  double cm_alpha = 0.0, cm_q_plus_cm_alpha_dot = 0.0;
};
PitchDerivatives pitch_derivatives(const kinematics::FirstHarmonic& cm, double amplitude, double reduced_frequency);

}  // namespace dynstab::implicit
