// Implicit pseudo-time iterations and the steady solver (dynstab/implicit/steady.hpp).
#include "dynstab/implicit/steady.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

#include "dynstab/errors.hpp"
#include "pseudo_time_loop.hpp"

namespace dynstab::implicit {

namespace {

constexpr std::size_t sz(index_t i) { return static_cast<std::size_t>(i); }
using Clock = std::chrono::steady_clock;

}  // namespace

PseudoTimeIterator::PseudoTimeIterator(const solver::FvMesh& mesh, solver::Gas gas, PseudoTimeSettings settings)
    : mesh_(mesh), gas_(gas), settings_(settings), lusgs_(mesh, gas, settings.lusgs), cfl_(settings.cfl_start),
      r_(mesh.n_cells), du_(mesh.n_cells), inv_dtau_(sz(mesh.n_cells), 0.0), theta_(sz(mesh.n_cells), 1.0) {
  if (!(settings_.cfl_start > 0.0) || !(settings_.cfl_max >= settings_.cfl_start))
    throw InputError("implicit: need 0 < cfl_start <= cfl_max, got " + std::to_string(settings_.cfl_start) + ", " +
                     std::to_string(settings_.cfl_max));
  if (!(settings_.cfl_growth >= 1.0))
    throw InputError("implicit: cfl_growth must be >= 1, got " + std::to_string(settings_.cfl_growth));
  if (!(settings_.max_change > 0.0))
    throw InputError("implicit: max_change must be > 0, got " + std::to_string(settings_.max_change));
  lusgs_.split_over(settings_.processes);  // block Jacobi across processes (none: nothing)
}

std::array<double, 5> PseudoTimeIterator::iterate(solver::State& u, const solver::RigidFrame& frame,
                                                  const PseudoRhs& rhs, double a) {
  const index_t n = mesh_.n_cells;
  // 1. The defect.
  auto tic = Clock::now();
  auto toc = [&](double& acc) {
    const auto now = Clock::now();
    acc += std::chrono::duration<double>(now - tic).count();
    tic = now;
  };
  ++timings_.iterations;
  const ProcessSums& processes = settings_.processes;
  if (processes) processes.exchange(u);
  rhs(u, r_);
  if (processes) processes.mask(r_);
  const std::array<double, 5> norms = processes.whole_norms(r_);
  toc(timings_.rhs);
  // 2. The first-order operator at u.
  lusgs_.linearise(u, frame);
  toc(timings_.linearise);
  const auto ws = lusgs_.wave_sum();
  const double gm1 = gas_.gamma - 1.0;
  const double mc = settings_.max_change;
  for (;;) {
    // 3. Local pseudo-time steps and the LU-SGS solve.
    const double cfl = cfl_;
    solver::parallel_for(n, [&](index_t c) { inv_dtau_[sz(c)] = ws[sz(c)] / (2.0 * cfl * mesh_.volume[sz(c)]); });
    if (gmres_)
      newton_krylov_solve(u, rhs, a);
    else
      lusgs_.solve(r_, inv_dtau_, a, du_);
    toc(timings_.solve);
    // 4. Local under-relaxation θ_c, then the new state, written only if every cell is valid.
    const double bad = solver::parallel_min(n, [&](index_t c) {
      const std::size_t i = sz(c);
      const double rho = u.rho[i], inv = 1.0 / rho;
      const double ux = u.mx[i] * inv, uy = u.my[i] * inv, uz = u.mz[i] * inv;
      const double p = gm1 * (u.energy[i] - 0.5 * rho * (ux * ux + uy * uy + uz * uz));
      const double drho = du_.rho[i];
      const double dp = gm1 * (du_.energy[i] - (ux * du_.mx[i] + uy * du_.my[i] + uz * du_.mz[i]) +
                               0.5 * (ux * ux + uy * uy + uz * uz) * drho);
      double th = 1.0;
      if (std::abs(drho) > mc * rho) th = std::min(th, mc * rho / std::abs(drho));
      if (std::abs(dp) > mc * p) th = std::min(th, mc * p / std::abs(dp));
      theta_[i] = th;
      const double rho1 = rho + th * drho;
      const double mx = u.mx[i] + th * du_.mx[i], my = u.my[i] + th * du_.my[i], mz = u.mz[i] + th * du_.mz[i];
      const double p1 = gas_.pressure(rho1, mx, my, mz, u.energy[i] + th * du_.energy[i]);
      return (rho1 > 0.0 && p1 > 0.0) ? std::numeric_limits<double>::infinity() : static_cast<double>(c);
    });
    const bool valid = bad == std::numeric_limits<double>::infinity();
    if (processes ? processes.all(valid) : valid) {  // every process takes the same Courant number
      solver::parallel_for(n, [&](index_t c) {
        const std::size_t i = sz(c);
        const double th = theta_[i];
        u.rho[i] += th * du_.rho[i];
        u.mx[i] += th * du_.mx[i];
        u.my[i] += th * du_.my[i];
        u.mz[i] += th * du_.mz[i];
        u.energy[i] += th * du_.energy[i];
      });
      // 5. The CFL ramp.
      cfl_ = std::min(settings_.cfl_max, cfl_ * settings_.cfl_growth);
      toc(timings_.update);
      return norms;
    }
    toc(timings_.update);
    cfl_ *= 0.25;
    if (cfl_ < 1e-6 * settings_.cfl_start) {
      if (valid) throw solver::BadStateError("implicit: no pseudo-time step keeps another process's cells valid", -1,
                                             0.0, 0.0);
      const std::size_t i = static_cast<std::size_t>(bad);
      const index_t orig = mesh_.cell_from_mesh[i];
      const solver::Primitive q = u.primitive(static_cast<index_t>(i), gas_);
      throw solver::BadStateError("implicit: no pseudo-time step keeps cell " + std::to_string(orig) + " at (" +
                                      std::to_string(mesh_.cx[i]) + ", " + std::to_string(mesh_.cy[i]) + ", " +
                                      std::to_string(mesh_.cz[i]) + ") valid",
                                  orig, q.rho, q.p);
    }
  }
}

void check(const NewtonKrylovSettings& nk) {
  if (nk.vectors < 0 || !(nk.forcing > 0.0 && nk.forcing < 1.0) ||
      !(nk.perturbation > 0.0 && nk.perturbation <= 1e-3))
    throw InputError("implicit: Newton-Krylov needs vectors >= 0, 0 < forcing < 1 and 0 < perturbation <= 1e-3, got " +
                     std::to_string(nk.vectors) + ", " + std::to_string(nk.forcing) + ", " +
                     std::to_string(nk.perturbation));
}

void PseudoTimeIterator::set_newton_krylov(NewtonKrylovSettings nk) {
  check(nk);
  nk_ = nk;
  if (nk.vectors == 0) {
    gmres_.reset();
    u_eps_ = {};
    r_eps_ = {};
    return;
  }
  if (!gmres_ || gmres_->vectors() != nk.vectors) gmres_ = std::make_unique<Gmres>(mesh_.n_cells, nk.vectors);
  if (settings_.processes) gmres_->set_dot(settings_.processes.dot);  // over every process's own cells
  u_eps_.resize(mesh_.n_cells);
  r_eps_.resize(mesh_.n_cells);
}

// Step 3 by GMRES on (1/Δτ − ∂r/∂u) ΔU = r(u): r(u) is in r_, the LU-SGS operator is
// linearised at u, inv_dtau_ set; ΔU to du_.
void PseudoTimeIterator::newton_krylov_solve(const solver::State& u, const PseudoRhs& rhs, double a) {
  const index_t n = mesh_.n_cells;
  // Split over processes: the products and norms over every process's own cells, the
  // perturbed state's halo from its owners, the halo's entries of each product zeroed (the
  // Krylov vectors hold the own cells only; LU-SGS is the block-Jacobi preconditioner).
  const ProcessSums& processes = settings_.processes;
  const auto inner = [&](const solver::State& x, const solver::State& y) {
    return processes ? processes.dot(x, y) : dot(x, y);
  };
  const double entries = 5.0 * static_cast<double>(std::max<index_t>(processes ? processes.cells : n, 1));
  const double u_rms = std::sqrt(inner(u, u) / entries);
  const auto u_vars = u.vars();
  const auto r_vars = r_.vars();
  const StateOperator jacobian_system = [&](const solver::State& z, solver::State& y) {
    const double z_rms = std::sqrt(inner(z, z) / entries);
    if (!(z_rms > 0.0)) {
      for (auto* v : y.vars()) std::fill(v->begin(), v->end(), 0.0);
      return;
    }
    const double eps = nk_.perturbation * (1.0 + u_rms) / z_rms;
    const auto z_vars = z.vars();
    auto ue = u_eps_.vars();
    solver::parallel_for(n, [&](index_t c) {
      for (std::size_t k = 0; k < 5; ++k) (*ue[k])[sz(c)] = (*u_vars[k])[sz(c)] + eps * (*z_vars[k])[sz(c)];
    });
    if (processes) processes.exchange(u_eps_);
    rhs(u_eps_, r_eps_);
    const auto re = r_eps_.vars();
    auto y_vars = y.vars();
    solver::parallel_for(n, [&](index_t c) {
      const double d = inv_dtau_[sz(c)];
      for (std::size_t k = 0; k < 5; ++k)
        (*y_vars[k])[sz(c)] = d * (*z_vars[k])[sz(c)] - ((*re[k])[sz(c)] - (*r_vars[k])[sz(c)]) / eps;
    });
    if (processes) processes.mask(y);
  };
  const StateOperator lusgs = [&](const solver::State& v, solver::State& z) { lusgs_.solve(v, inv_dtau_, a, z); };
  last_krylov_ = gmres_->solve(jacobian_system, lusgs, r_, du_, nk_.forcing);
}

namespace {

/// One pseudo-time iteration of one state per step.
class SteadyStepper final : public solver::Stepper {
 public:
  SteadyStepper(PseudoTimeIterator& iterator, const solver::FreeStream& free_stream, const PseudoRhs& rhs,
                solver::State& u, const solver::RigidFrame& frame, const solver::LoadReference& ref,
                SteadyResult& result)
      : it_(iterator), fs_(free_stream), rhs_(rhs), u_(u), frame_(frame), ref_(ref), res_(result) {}
  solver::StepRecord advance(long) override {
    solver::StepRecord r;
    r.cfl = it_.cfl();
    r.residual = it_.iterate(u_, frame_, rhs_, 0.0);
    krylov_ = {};
    if (it_.newton_krylov()) {
      krylov_ = it_.last_krylov();
      res_.krylov_iterations += krylov_.iterations;
    }
    res_.loads = it_.settings().processes.whole_loads(it_.mesh(), u_, fs_, ref_);
    r.loads = {res_.loads.total.coefficients};
    return r;
  }
  const KrylovResult* krylov() const { return &krylov_; }

 private:
  PseudoTimeIterator& it_;
  const solver::FreeStream& fs_;
  const PseudoRhs& rhs_;
  solver::State& u_;
  const solver::RigidFrame& frame_;
  const solver::LoadReference& ref_;
  SteadyResult& res_;
  KrylovResult krylov_;
};

/// The method switches of SteadySettings after a step the solve goes on from: the limiter
/// frozen once the residual has dropped by freeze_limiter_drop, Newton–Krylov from its
/// switch on (freezing the limiter then).
class MethodSwitch final : public solver::StepObserver {
 public:
  MethodSwitch(const SteadySettings& s, PseudoTimeIterator& iterator, solver::LimiterFreeze* limiter, SteadyResult& result)
      : s_(s), it_(iterator), limiter_(limiter), res_(result) {}
  void after_step(const solver::StepRecord& r, bool last) override {
    if (last || !limiter_) return;
    const int k = static_cast<int>(r.step);
    if (res_.limiter_frozen_at == 0 && r.residual_drop <= s_.freeze_limiter_drop) {
      limiter_->freeze();  // from the next evaluation on
      res_.limiter_frozen_at = k;
    }
    if (s_.newton_krylov.vectors > 0 && res_.newton_krylov_from == 0 &&
        (r.residual_drop <= s_.newton_krylov_drop || k >= s_.newton_krylov_after)) {
      if (res_.limiter_frozen_at == 0 && !(s_.freeze_limiter_drop > 0.0)) {
        limiter_->freeze();
        res_.limiter_frozen_at = k;
      }
      it_.set_newton_krylov(s_.newton_krylov);
      res_.newton_krylov_from = k + 1;
    }
  }

 private:
  const SteadySettings& s_;
  PseudoTimeIterator& it_;
  solver::LimiterFreeze* limiter_;
  SteadyResult& res_;
};

}  // namespace

SteadyResult solve_steady(const solver::FvMesh& mesh, const solver::FreeStream& free_stream, const PseudoRhs& rhs,
                          solver::State& u, const solver::RigidFrame& frame, const solver::LoadReference& ref,
                          const SteadySettings& s, const std::function<void(const SteadyIteration&)>& on_iteration,
                          solver::LimiterFreeze* limiter, const PseudoTimeResume& resume) {
  if (s.max_iterations < 1) throw InputError("implicit: steady max_iterations must be >= 1");
  if (s.loads_window < 2) throw InputError("implicit: steady loads_window must be >= 2");
  if (s.freeze_limiter_drop > 0.0 && !limiter)
    throw InputError("implicit: freeze_limiter_drop is set but no residual's limiter is given to freeze");
  check(s.newton_krylov);
  const bool newton_krylov = s.newton_krylov.vectors > 0;
  if (newton_krylov && !limiter)
    throw InputError("implicit: Newton-Krylov is set but no residual's limiter is given to freeze");
  // A frozen limiter's ψ belong to the state it was frozen at, which a progress does not keep.
  if ((resume.from || resume.after) && (s.freeze_limiter_drop > 0.0 || newton_krylov))
    throw InputError("implicit: a resumable steady solve needs the limiter live (no freeze_limiter_drop, no "
                     "newton_krylov)");
  if (resume.from && resume.from->windows.size() != 1)
    throw InputError("implicit: a steady solve resumes from one loads window, got " +
                     std::to_string(resume.from->windows.size()));
  // The limiter is live again on every way out (a frozen residual must not reach a motion run).
  struct Release {
    solver::LimiterFreeze* r;
    ~Release() {
      if (r) r->release();
    }
  } release{s.freeze_limiter_drop > 0.0 || newton_krylov ? limiter : nullptr};
  const auto t0 = Clock::now();
  PseudoTimeIterator it(mesh, free_stream.gas, s.pseudo);
  SteadyResult res;
  solver::Convergence convergence = pseudo_time_convergence(s, 1);
  const long first = continue_from(resume, it, convergence);
  SteadyStepper stepper(it, free_stream, rhs, u, frame, ref, res);
  IterationReport report(on_iteration, stepper.krylov());
  ProgressReport progress(resume, it, convergence);
  MethodSwitch method_switch(s, it, release.r, res);
  solver::StepObserver* const observers[] = {&report, &progress, &method_switch};
  const solver::RunOutcome out = solver::run_steps(stepper, convergence, first, s.max_iterations, observers);
  res.iterations = static_cast<int>(out.steps);
  res.first_residual = convergence.first_residual();
  if (out.steps > first) {
    res.converged = out.converged;
    res.residual_drop = out.residual_drop;
    res.loads_change = out.load_change;
  }
  res.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  res.timings = it.timings();
  return res;
}

SteadyResult solve_steady(solver::LimiterFreeze& residual, solver::State& u, const solver::RigidFrame& frame,
                          const solver::LoadReference& ref, const SteadySettings& settings,
                          const std::function<void(const SteadyIteration&)>& on_iteration) {
  const PseudoRhs rhs = [&](const solver::State& v, solver::State& r) { residual.evaluate(v, frame, r); };
  const solver::Residual& r = residual.residual();
  return solve_steady(r.mesh(), r.free_stream(), rhs, u, frame, ref, settings, on_iteration, &residual);
}

SteadyResult solve_steady(solver::Residual& residual, solver::State& u, const solver::RigidFrame& frame,
                          const solver::LoadReference& ref, const SteadySettings& settings,
                          const std::function<void(const SteadyIteration&)>& on_iteration) {
  solver::LimiterFreeze limiter(residual);
  return solve_steady(limiter, u, frame, ref, settings, on_iteration);
}

solver::SteadyUpdate steady_update(const solver::FvMesh& mesh, solver::Gas gas, PseudoTimeSettings settings,
                                   NewtonKrylovSwitch nk) {
  auto pseudo = std::make_shared<PseudoTimeIterator>(mesh, gas, settings);
  check(nk.settings);
  struct Counters {
    double first = 0.0;    // the loop's first density residual
    long iterations = 0;   // iterations so far, over every resume
  };
  auto counters = std::make_shared<Counters>();
  solver::SteadyUpdate update;
  update.advance = [pseudo, nk, counters](solver::LimiterFreeze& residual, const solver::RigidFrame& frame,
                                          solver::State& u, const solver::State& dudt) {
    bool fresh = true;  // the first evaluation is at u itself: dudt; retries re-evaluate
    const PseudoRhs rhs = [&](const solver::State& v, solver::State& r) {
      if (fresh) {
        r = dudt;
        fresh = false;
      } else {
        residual.evaluate(v, frame, r);
      }
    };
    const double norm = pseudo->iterate(u, frame, rhs, 0.0)[0];  // L2 of dudt: the loop's residual
    const long iterations = ++counters->iterations;
    if (iterations == 1) counters->first = norm;
    if (nk.settings.vectors > 0 && !pseudo->newton_krylov() &&
        (norm <= nk.drop * counters->first || iterations >= nk.after)) {
      if (nk.freeze) residual.freeze();
      pseudo->set_newton_krylov(nk.settings);
    }
  };
  // A checkpoint keeps the CFL ramp, the counters and the switch (the loop keeps the limiter).
  update.save = [pseudo, counters]() -> solver::SteadyUpdate::Fields {
    return {{"update.cfl", solver::exact_number(pseudo->cfl())},
            {"update.first_residual", solver::exact_number(counters->first)},
            {"update.iterations", std::to_string(counters->iterations)},
            {"update.newton_krylov", pseudo->newton_krylov() ? "on" : "off"}};
  };
  update.cfl = [pseudo]() { return pseudo->cfl(); };
  update.restore = [pseudo, nk, counters](const solver::StateFile& checkpoint) {
    pseudo->set_cfl(std::stod(checkpoint.at("update.cfl")));
    counters->first = std::stod(checkpoint.at("update.first_residual"));
    counters->iterations = std::stol(checkpoint.at("update.iterations"));
    const bool on = checkpoint.at("update.newton_krylov") == "on";
    if (on && nk.settings.vectors == 0)
      throw InputError("implicit: the steady checkpoint is of a Newton-Krylov run, this update has none");
    pseudo->set_newton_krylov(on ? nk.settings : NewtonKrylovSettings{});
  };
  return update;
}

}  // namespace dynstab::implicit
