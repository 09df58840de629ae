// The one run loop (dynstab/solver/run_loop.hpp).
#include "dynstab/solver/run_loop.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "dynstab/errors.hpp"

namespace dynstab::solver {

LoadWindow::LoadWindow(std::size_t size, WatchedCoefficients watched) : size_(size), watched_(watched) {
  if (size < 1) throw InputError("loads window: its length must be >= 1 step");
}

void LoadWindow::push(const Coefficients& c) {
  values_.push_back(c);
  while (values_.size() > size_) values_.pop_front();
}

void LoadWindow::assign(const std::vector<Coefficients>& values) {
  values_.assign(values.begin(), values.end());
  while (values_.size() > size_) values_.pop_front();
}

double LoadWindow::spread() const {
  double spread = 0.0;
  for (std::size_t k = 0; k < watched_.size(); ++k) {
    if (!watched_[k] || values_.empty()) continue;
    double lo = values_.front()[k], hi = lo;
    for (const Coefficients& c : values_) {
      if (std::isnan(c[k])) return std::numeric_limits<double>::quiet_NaN();
      lo = std::min(lo, c[k]), hi = std::max(hi, c[k]);
    }
    spread = std::max(spread, hi - lo);
  }
  return spread;
}

double coefficient_spread(std::span<const Coefficients> window, const WatchedCoefficients& watched) {
  LoadWindow w(std::max<std::size_t>(window.size(), 1), watched);
  w.assign({window.begin(), window.end()});
  return w.spread();
}

Convergence::Convergence(ConvergenceTest test, std::size_t window, std::size_t instances, WatchedCoefficients watched,
                         double residual_reference)
    : test_(test), reference_(residual_reference), windows_(instances, LoadWindow(window, watched)) {
  if (instances < 1) throw InputError("convergence: no instance to watch");
  if (!(test.residual_drop >= 0.0) || !(test.load_tolerance >= 0.0) ||
      (test.residual_drop == 0.0 && test.load_tolerance == 0.0))
    throw InputError("convergence: residual_drop and load_tolerance must be >= 0 and not both 0, got " +
                     std::to_string(test.residual_drop) + ", " + std::to_string(test.load_tolerance));
}

bool Convergence::judge(StepRecord& r) {
  if (r.loads.size() != windows_.size())
    throw InputError("convergence: a step reports " + std::to_string(r.loads.size()) + " load sets for " +
                     std::to_string(windows_.size()) + " instances");
  if (!have_first_) {  // the first step judged: the reference of a fresh run
    first_residual_ = r.residual[0];
    have_first_ = true;
  }
  const double r0 = reference_ > 0.0 ? reference_ : first_residual_;
  r.residual_drop = r0 > 0.0 ? r.residual[0] / r0 : 0.0;
  bool full = true;
  double change = 0.0;
  for (std::size_t i = 0; i < windows_.size(); ++i) {
    windows_[i].push(r.loads[i]);
    full = full && windows_[i].full();
    const double s = windows_[i].spread();
    change = std::isnan(s) || std::isnan(change) ? std::numeric_limits<double>::quiet_NaN() : std::max(change, s);
  }
  r.load_change = full ? change : std::numeric_limits<double>::infinity();
  return test_.met(r.residual_drop, r.load_change);
}

void Convergence::restore(double first_residual, const std::vector<std::vector<Coefficients>>& windows) {
  if (windows.size() != windows_.size())
    throw InputError("convergence: a solve of " + std::to_string(windows_.size()) + " instances resumes from " +
                     std::to_string(windows.size()) + " loads windows");
  first_residual_ = first_residual;
  have_first_ = true;
  for (std::size_t i = 0; i < windows.size(); ++i) windows_[i].assign(windows[i]);
}

std::vector<std::vector<Coefficients>> Convergence::windows() const {
  std::vector<std::vector<Coefficients>> out;
  for (const LoadWindow& w : windows_) out.push_back(w.values());
  return out;
}

namespace {
RunOutcome run(Stepper& stepper, Convergence* convergence, long first_step, long max_steps,
               std::span<StepObserver* const> observers) {
  RunOutcome out;
  out.steps = first_step;
  for (long step = first_step + 1; step <= max_steps; ++step) {
    StepRecord record = stepper.advance(step);
    record.step = step;
    out.steps = step;
    if (convergence) {
      out.converged = convergence->judge(record);
      out.residual_drop = record.residual_drop;
      out.load_change = record.load_change;
    }
    const bool last = out.converged || step == max_steps;
    for (StepObserver* o : observers) o->after_step(record, last);
    if (out.converged) break;
  }
  return out;
}
}  // namespace

RunOutcome run_steps(Stepper& stepper, Convergence& convergence, long first_step, long max_steps,
                     std::span<StepObserver* const> observers) {
  return run(stepper, &convergence, first_step, max_steps, observers);
}

RunOutcome run_steps(Stepper& stepper, long first_step, long max_steps, std::span<StepObserver* const> observers) {
  return run(stepper, nullptr, first_step, max_steps, observers);
}

}  // namespace dynstab::solver
