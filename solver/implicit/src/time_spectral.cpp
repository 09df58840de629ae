// Time-spectral solution of a periodic motion (dynstab/implicit/time_spectral.hpp).
#include "dynstab/implicit/time_spectral.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

#include "dynstab/errors.hpp"

namespace dynstab::implicit {

namespace {
constexpr std::size_t sz(index_t i) { return static_cast<std::size_t>(i); }
using Clock = std::chrono::steady_clock;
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
  PseudoTimeProgress progress;
  progress.windows.resize(static_cast<std::size_t>(n));
  if (resume.from) {
    progress = *resume.from;
    it.set_cfl(progress.cfl);
    res.iterations = progress.iteration;
  }
  std::vector<std::vector<solver::Coefficients>>& windows = progress.windows;
  res.coefficients.assign(static_cast<std::size_t>(n), {});
  double r0 = s.residual_reference > 0.0 ? s.residual_reference : progress.first_residual;
  for (int k = progress.iteration + 1; k <= s.max_iterations; ++k) {
    const double cfl = it.cfl();
    double cfl_next = s.pseudo.cfl_max;
    std::array<double, 5> sumsq{};  // per equation, over the instances
    for (int i = 0; i < n; ++i) {
      // r_i = R(U_i; frame(t_i)) − Σ_{m≠i} d_im U_m, the others at their latest states.
      const PseudoRhs rhs = [&](const solver::State& v, solver::State& r) {
        residual.evaluate(v, frames[static_cast<std::size_t>(i)], r);
        solver::parallel_for(mesh.n_cells, [&](index_t c) {
          const std::size_t ci = sz(c);
          for (int m = 0; m < n; ++m) {
            if (m == i) continue;
            const double w = d[static_cast<std::size_t>(i * n + m)];
            const solver::State& um = instances[static_cast<std::size_t>(m)];
            for (int q = 0; q < solver::State::n_vars; ++q)
              (*r.vars()[static_cast<std::size_t>(q)])[ci] -= w * (*um.vars()[static_cast<std::size_t>(q)])[ci];
          }
        });
      };
      it.set_cfl(cfl);
      const auto norms = it.iterate(instances[static_cast<std::size_t>(i)], frames[static_cast<std::size_t>(i)], rhs, a);
      cfl_next = std::min(cfl_next, it.cfl());
      for (std::size_t q = 0; q < norms.size(); ++q) sumsq[q] += norms[q] * norms[q];
    }
    it.set_cfl(cfl_next);
    SteadyIteration rec;
    rec.iteration = k;
    rec.cfl = cfl;
    for (std::size_t q = 0; q < sumsq.size(); ++q) rec.residual[q] = std::sqrt(sumsq[q] / n);  // rms over instances
    if (k == 1) {
      progress.first_residual = rec.residual[0];
      r0 = s.residual_reference > 0.0 ? s.residual_reference : rec.residual[0];
    }
    rec.residual_drop = r0 > 0.0 ? rec.residual[0] / r0 : 0.0;
    rec.loads_change = 0.0;
    for (int i = 0; i < n; ++i) {
      const auto ii = static_cast<std::size_t>(i);
      res.coefficients[ii] = solver::integrate_loads(mesh, instances[ii], residual.free_stream(), ref).total.coefficients;
      auto& w = windows[ii];
      w.push_back(res.coefficients[ii]);
      if (w.size() > static_cast<std::size_t>(s.loads_window)) w.erase(w.begin());
      rec.loads_change = w.size() == static_cast<std::size_t>(s.loads_window)
                             ? std::max(rec.loads_change, coefficient_spread(w, s.loads_watched))
                             : std::numeric_limits<double>::infinity();
    }
    rec.coefficients = res.coefficients.front();
    res.iterations = k;
    res.residual_drop = rec.residual_drop;
    res.loads_change = rec.loads_change;
    if (on_iteration) on_iteration(rec);
    if (rec.residual_drop <= s.residual_drop && rec.loads_change <= s.loads_tolerance) {
      res.converged = true;
      break;
    }
    if (resume.after && k < s.max_iterations) {
      progress.iteration = k;
      progress.cfl = it.cfl();
      resume.after(progress);
    }
  }
  res.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return res;
}

PitchDerivatives pitch_derivatives(const kinematics::FirstHarmonic& cm, double amplitude, double k) {
  if (!(amplitude > 0.0) || !(k > 0.0)) throw InputError("implicit: pitch derivatives need amplitude and k > 0");
  return {cm.in_phase / amplitude, cm.out_of_phase / (k * amplitude)};
}

}  // namespace dynstab::implicit
