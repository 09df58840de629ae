// Time-spectral solution of a periodic motion (dynstab/implicit/time_spectral.hpp).
#include "dynstab/implicit/time_spectral.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

#include "dynstab/errors.hpp"
#include "pseudo_time_loop.hpp"

namespace dynstab::implicit {

namespace {
constexpr std::size_t sz(index_t i) { return static_cast<std::size_t>(i); }
using Clock = std::chrono::steady_clock;

/// One sweep of pseudo-time iterations over the N coupled instances per step: instance after
/// instance, r_i = R(U_i; frame(t_i)) − Σ_{m≠i} d_im U_m with the others at their latest
/// states (Gauss–Seidel in n); one Courant number for the sweep, the smallest any instance
/// leaves for the next; the residual the rms over the instances.
class TimeSpectralStepper final : public solver::Stepper {
 public:
  TimeSpectralStepper(PseudoTimeIterator& iterator, solver::Residual& residual, std::vector<solver::State>& instances,
                      const std::vector<solver::RigidFrame>& frames, const std::vector<double>& d, double a,
                      const solver::LoadReference& ref, std::vector<solver::Coefficients>& coefficients)
      : it_(iterator), residual_(residual), instances_(instances), frames_(frames), d_(d), a_(a), ref_(ref),
        coefficients_(coefficients) {}
  solver::StepRecord advance(long) override {
    const int n = static_cast<int>(instances_.size());
    const solver::FvMesh& mesh = residual_.mesh();
    const double cfl = it_.cfl();
    double cfl_next = it_.settings().cfl_max;
    std::array<double, 5> sumsq{};  // per equation, over the instances
    for (int i = 0; i < n; ++i) {
      const PseudoRhs rhs = [&](const solver::State& v, solver::State& r) {
        residual_.evaluate(v, frames_[static_cast<std::size_t>(i)], r);
        solver::parallel_for(mesh.n_cells, [&](index_t c) {
          const std::size_t ci = sz(c);
          for (int m = 0; m < n; ++m) {
            if (m == i) continue;
            const double w = d_[static_cast<std::size_t>(i * n + m)];
            const solver::State& um = instances_[static_cast<std::size_t>(m)];
            for (int q = 0; q < solver::State::n_vars; ++q)
              (*r.vars()[static_cast<std::size_t>(q)])[ci] -= w * (*um.vars()[static_cast<std::size_t>(q)])[ci];
          }
        });
      };
      it_.set_cfl(cfl);
      const auto norms = it_.iterate(instances_[static_cast<std::size_t>(i)], frames_[static_cast<std::size_t>(i)], rhs, a_);
      cfl_next = std::min(cfl_next, it_.cfl());
      for (std::size_t q = 0; q < norms.size(); ++q) sumsq[q] += norms[q] * norms[q];
    }
    it_.set_cfl(cfl_next);
    solver::StepRecord r;
    r.cfl = cfl;
    for (std::size_t q = 0; q < sumsq.size(); ++q) r.residual[q] = std::sqrt(sumsq[q] / n);  // rms over instances
    const ProcessSums& processes = it_.settings().processes;
    for (std::size_t i = 0; i < instances_.size(); ++i)
      coefficients_[i] = processes.whole_loads(mesh, instances_[i], residual_.free_stream(), ref_).total.coefficients;
    r.loads = coefficients_;
    return r;
  }

 private:
  PseudoTimeIterator& it_;
  solver::Residual& residual_;
  std::vector<solver::State>& instances_;
  const std::vector<solver::RigidFrame>& frames_;
  const std::vector<double>& d_;
  double a_;
  const solver::LoadReference& ref_;
  std::vector<solver::Coefficients>& coefficients_;
};

}  // namespace

std::vector<double> spectral_derivative_matrix(int n, double period) {
  if (n < 3 || n % 2 == 0) throw InputError("implicit: time-spectral instances must be odd and >= 3, got " + std::to_string(n));
  if (!(period > 0.0)) throw InputError("implicit: time-spectral period must be > 0");
  const double pi = std::numbers::pi;
  std::vector<double> d(static_cast<std::size_t>(n * n), 0.0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      if (i == j) continue;
      const int k = i - j;
      const double sign = (k % 2 == 0) ? 1.0 : -1.0;
      d[static_cast<std::size_t>(i * n + j)] = pi / period * sign / std::sin(pi * k / n);
    }
  return d;
}

TimeSpectralResult solve_time_spectral(solver::Residual& residual, std::vector<solver::State>& instances,
                                       const solver::State& start, double period, const FrameAtTime& frame_at,
                                       const solver::LoadReference& ref, const TimeSpectralSettings& ts,
                                       const std::function<void(const SteadyIteration&)>& on_iteration,
                                       const PseudoTimeResume& resume) {
  const auto t0 = Clock::now();
  const int n = ts.instances;
  const std::vector<double> d = spectral_derivative_matrix(n, period);
  const SteadySettings& s = ts.iterations;
  if (s.max_iterations < 1 || s.loads_window < 2)
    throw InputError("implicit: time-spectral needs max_iterations >= 1 and loads_window >= 2");
  if (!(ts.preconditioning >= 0.0)) throw InputError("implicit: time-spectral preconditioning must be >= 0");
  if (s.freeze_limiter_drop > 0.0)  // the instances share one residual, hence one limiter
    throw InputError("implicit: time-spectral iterations cannot freeze the limiter (freeze_limiter_drop)");
  if (s.newton_krylov.vectors > 0)  // its iterations are LU-SGS on coupled instances
    throw InputError("implicit: time-spectral iterations have no Newton-Krylov variant (newton_krylov)");
  const solver::FvMesh& mesh = residual.mesh();
  if (instances.empty()) instances.assign(static_cast<std::size_t>(n), start);
  if (static_cast<int>(instances.size()) != n)
    throw InputError("implicit: " + std::to_string(instances.size()) + " instances given for N = " + std::to_string(n));

  if (resume.from && resume.from->windows.size() != static_cast<std::size_t>(n))
    throw InputError("implicit: a time-spectral solve of " + std::to_string(n) + " instances resumes from " +
                     std::to_string(resume.from->windows.size()) + " loads windows");

  TimeSpectralResult res;
  std::vector<solver::RigidFrame> frames;
  for (int i = 0; i < n; ++i) {
    res.times.push_back(period * i / n);
    frames.push_back(frame_at(res.times.back()));
  }
  const double omega = 2.0 * std::numbers::pi / period;
  const double a = ts.preconditioning * omega * (n - 1) / 2;  // spectral radius ωK
  PseudoTimeIterator it(mesh, residual.free_stream().gas, s.pseudo);
  solver::Convergence convergence = pseudo_time_convergence(s, static_cast<std::size_t>(n));
  const long first = continue_from(resume, it, convergence);
  res.iterations = static_cast<int>(first);
  res.coefficients.assign(static_cast<std::size_t>(n), {});
  TimeSpectralStepper stepper(it, residual, instances, frames, d, a, ref, res.coefficients);
  IterationReport report(on_iteration, nullptr);
  ProgressReport progress(resume, it, convergence);
  solver::StepObserver* const observers[] = {&report, &progress};
  const solver::RunOutcome out = solver::run_steps(stepper, convergence, first, s.max_iterations, observers);
  res.iterations = static_cast<int>(out.steps);
  if (out.steps > first) {
    res.converged = out.converged;
    res.residual_drop = out.residual_drop;
    res.loads_change = out.load_change;
  }
  res.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return res;
}

PitchDerivatives pitch_derivatives(const kinematics::FirstHarmonic& cm, double amplitude, double k) {
  if (!(amplitude > 0.0) || !(k > 0.0)) throw InputError("implicit: pitch derivatives need amplitude and k > 0");
  return {cm.in_phase / amplitude, cm.out_of_phase / (k * amplitude)};
}

}  // namespace dynstab::implicit
