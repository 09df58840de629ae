// The one loop every iterative solve runs (docs/design.md §4, "One run loop").
//
// A *stepper* advances the solution by one step (a time step, or a pseudo-time iteration
// of one or several coupled instances) and reports what it measured; *observers* watch each
// step: saving checkpoints, printing progress, switching the method (limiter freeze,
// Newton–Krylov), stopping on request (by throwing). The loop itself owns the convergence
// test, the same for every method: the density residual has fallen by `residual_drop` from
// its reference and no watched load coefficient of any instance has moved by more than
// `load_tolerance` over the last `window` steps (a criterion set to 0 is off).
//
//   for step = first+1 … max_steps:
//     record ← stepper.advance(step)          (norms, Courant number, loads per instance)
//     convergence.judge(record)               (residual drop, load change; converged?
//                                              time-accurate runs have none: all steps)
//     observers.after_step(record, last)      (last: converged or the step limit)
//     stop when converged or at max_steps
#pragma once

#include <array>
#include <cstddef>
#include <deque>
#include <functional>
#include <limits>
#include <span>
#include <utility>
#include <vector>

#include "dynstab/solver/loads.hpp"

namespace dynstab::solver {

/// Which of CA, CY, CN, Cl, Cm, Cn a loads criterion watches.
using WatchedCoefficients = std::array<bool, 6>;
inline constexpr WatchedCoefficients all_coefficients{true, true, true, true, true, true};

/// The last `size` coefficient sets of one instance, oldest first: the loads window of the
/// convergence test.
class LoadWindow {
 public:
  explicit LoadWindow(std::size_t size = 2, WatchedCoefficients watched = all_coefficients);
  void push(const Coefficients& c);
  bool full() const { return values_.size() == size_; }
  /// max − min of each watched coefficient over the sets held, the largest of them; a
  /// coefficient that is not a number makes it NaN (never converged).
  double spread() const;
  std::size_t size() const { return size_; }
  /// The sets held, oldest first (checkpoints), and back (the newest `size` kept).
  std::vector<Coefficients> values() const { return {values_.begin(), values_.end()}; }
  void assign(const std::vector<Coefficients>& values);

 private:
  std::size_t size_;
  WatchedCoefficients watched_;
  std::deque<Coefficients> values_;
};

/// max − min of each watched coefficient over `window`, the largest (0 when empty).
double coefficient_spread(std::span<const Coefficients> window, const WatchedCoefficients& watched = all_coefficients);

/// What a stepper reports after a step; the loop fills residual_drop and load_change.
struct StepRecord {
  long step = 0;                     // steps done, over every resume (1 after the first)
  double cfl = 0.0;                  // the Courant number the step used
  std::array<double, 5> residual{};  // L2 norms the step measured (as the stepper defines)
  std::vector<Coefficients> loads;   // one set per instance, after the step
  double residual_drop = 1.0;        // density norm / its reference
  double load_change = std::numeric_limits<double>::infinity();  // over the windows; ∞ until all are full
};

/// The convergence test (0: that criterion is off; not both).
struct ConvergenceTest {
  double residual_drop = 1e-3;
  double load_tolerance = 1e-4;
  bool met(double residual_drop_now, double load_change_now) const {
    return (residual_drop <= 0.0 || residual_drop_now <= residual_drop) &&
           (load_tolerance <= 0.0 || load_change_now <= load_tolerance);
  }
};

/// The loop's convergence state: the residual reference and one loads window per instance.
class Convergence {
 public:
  /// `residual_reference` > 0: the density norm the drop is measured from (e.g. the first
  /// residual of the solve a restart continues); 0: the first step's.
  Convergence(ConvergenceTest test, std::size_t window, std::size_t instances,
              WatchedCoefficients watched = all_coefficients, double residual_reference = 0.0);
  /// Fills record.residual_drop and record.load_change; true when the test holds. The first
  /// record judged (of a run not restored) gives the first residual.
  bool judge(StepRecord& record);
  /// Continue a solve: its first residual and its windows (oldest first, one per instance).
  void restore(double first_residual, const std::vector<std::vector<Coefficients>>& windows);
  double first_residual() const { return first_residual_; }
  std::vector<std::vector<Coefficients>> windows() const;

 private:
  ConvergenceTest test_;
  double reference_;
  double first_residual_ = 0.0;
  bool have_first_ = false;
  std::vector<LoadWindow> windows_;
};

/// One step of a marching method.
class Stepper {
 public:
  virtual ~Stepper() = default;
  /// Takes step number `step` (1-based, over every resume) and reports it; throws
  /// BadStateError when no valid state follows.
  virtual StepRecord advance(long step) = 0;
};

/// Watches the steps. May throw to stop the run (a stop request, after its checkpoint).
class StepObserver {
 public:
  virtual ~StepObserver() = default;
  /// After every step, in the order the observers were given; `last`: the run ends with this
  /// step (converged, or at the step limit).
  virtual void after_step(const StepRecord& record, bool last) = 0;
};

/// An observer from a function (a run's own outputs).
class ObserverFunction final : public StepObserver {
 public:
  explicit ObserverFunction(std::function<void(const StepRecord&, bool)> f) : f_(std::move(f)) {}
  void after_step(const StepRecord& record, bool last) override { f_(record, last); }

 private:
  std::function<void(const StepRecord&, bool)> f_;
};

struct RunOutcome {
  long steps = 0;  // the last step taken, over every resume
  bool converged = false;
  double residual_drop = 1.0;
  double load_change = std::numeric_limits<double>::infinity();
};

/// Steps first_step+1 … max_steps until `convergence` holds (a run resumed from step
/// `first_step` goes on exactly as if it had never stopped).
RunOutcome run_steps(Stepper& stepper, Convergence& convergence, long first_step, long max_steps,
                     std::span<StepObserver* const> observers = {});
/// The same without a convergence test: every step to max_steps (time-accurate marching).
RunOutcome run_steps(Stepper& stepper, long first_step, long max_steps, std::span<StepObserver* const> observers = {});

}  // namespace dynstab::solver
