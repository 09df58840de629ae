// What the pseudo-time solves (steady, rotating frame, time-spectral) share around the run
// loop (dynstab/solver/run_loop.hpp): the caller's per-iteration report and the progress a
// checkpoint keeps. Internal to the implicit library.
#pragma once

#include <functional>

#include "dynstab/implicit/steady.hpp"
#include "dynstab/solver/run_loop.hpp"

namespace dynstab::implicit {

/// Hands each step to the caller's on_iteration as a SteadyIteration (instance 0's loads).
class IterationReport final : public solver::StepObserver {
 public:
  /// `krylov`: the stepper's last GMRES solve (null: the method has none).
  IterationReport(const std::function<void(const SteadyIteration&)>& on_iteration, const KrylovResult* krylov)
      : on_iteration_(on_iteration), krylov_(krylov) {}
  void after_step(const solver::StepRecord& r, bool) override {
    if (!on_iteration_) return;
    SteadyIteration it;
    it.iteration = static_cast<int>(r.step);
    it.cfl = r.cfl;
    it.residual = r.residual;
    it.residual_drop = r.residual_drop;
    it.loads_change = r.load_change;
    it.coefficients = r.loads.front();
    if (krylov_) it.krylov = *krylov_;
    on_iteration_(it);
  }

 private:
  const std::function<void(const SteadyIteration&)>& on_iteration_;
  const KrylovResult* krylov_;
};

/// Tells resume.after where the iterations stand after every step the solve goes on from
/// (not the converged one, nor the last): what a checkpoint needs to continue exactly.
class ProgressReport final : public solver::StepObserver {
 public:
  ProgressReport(const PseudoTimeResume& resume, const PseudoTimeIterator& iterator,
                 const solver::Convergence& convergence)
      : resume_(resume), iterator_(iterator), convergence_(convergence) {}
  void after_step(const solver::StepRecord& r, bool last) override {
    if (last || !resume_.after) return;
    PseudoTimeProgress p;
    p.iteration = static_cast<int>(r.step);
    p.cfl = iterator_.cfl();
    p.first_residual = convergence_.first_residual();
    p.windows = convergence_.windows();
    resume_.after(p);
  }

 private:
  const PseudoTimeResume& resume_;
  const PseudoTimeIterator& iterator_;
  const solver::Convergence& convergence_;
};

/// The convergence of a pseudo-time solve of `instances` instances from its settings, and
/// the iteration it continues from (resume.from: its Courant number set on `iterator`).
inline long continue_from(const PseudoTimeResume& resume, PseudoTimeIterator& iterator,
                          solver::Convergence& convergence) {
  if (!resume.from) return 0;
  iterator.set_cfl(resume.from->cfl);
  convergence.restore(resume.from->first_residual, resume.from->windows);
  return resume.from->iteration;
}

inline solver::Convergence pseudo_time_convergence(const SteadySettings& s, std::size_t instances) {
  return solver::Convergence({s.residual_drop, s.loads_tolerance}, static_cast<std::size_t>(s.loads_window), instances,
                             s.loads_watched, s.residual_reference);
}

}  // namespace dynstab::implicit
