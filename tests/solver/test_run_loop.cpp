// The run loop's convergence test and its loop (dynstab/solver/run_loop.hpp), against
// hand-counted sequences.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "dynstab/errors.hpp"
#include "dynstab/solver/run_loop.hpp"

namespace dynstab::solver {
namespace {

// The loads criterion's spread: max − min over the window of the watched coefficients.
TEST(CoefficientSpread, IsTheLargestRangeOfTheWatchedCoefficients) {
  const std::vector<Coefficients> window{{0.5, 0, 1, -0.2, 3, 0}, {0.6, 0, 1, -0.2, 3.001, 0}};
  EXPECT_NEAR(coefficient_spread(window), 0.1, 1e-15);  // CA moves most
  EXPECT_NEAR(coefficient_spread(window, {false, false, false, false, true, false}), 0.001, 1e-12);
  EXPECT_EQ(coefficient_spread(window, {false, false, false, true, false, false}), 0.0);  // Cl steady
  EXPECT_EQ(coefficient_spread(std::vector<Coefficients>{}), 0.0);
}

TEST(LoadWindow, KeepsTheNewestSetsAndANotANumberNeverConverges) {
  LoadWindow w(3);
  for (double ca : {9.0, 1.0, 1.5}) w.push({ca, 0, 0, 0, 0, 0});
  EXPECT_TRUE(w.full());
  EXPECT_EQ(w.spread(), 8.0);
  w.push({1.25, 0, 0, 0, 0, 0});  // 9 leaves
  EXPECT_EQ(w.spread(), 0.5);
  ASSERT_EQ(w.values().size(), 3u);
  EXPECT_EQ(w.values().front()[0], 1.0);
  w.push({std::nan(""), 0, 0, 0, 0, 0});
  EXPECT_TRUE(std::isnan(w.spread()));
  EXPECT_THROW(LoadWindow(0), InputError);
}

TEST(Convergence, MeasuresTheDropFromTheFirstStepAndTheChangeOverEveryInstance) {
  Convergence c({1e-2, 0.1}, 2, 2);
  StepRecord r;
  r.step = 1;
  r.residual[0] = 4.0;
  r.loads = {Coefficients{1, 0, 0, 0, 0, 0}, Coefficients{0, 0, 0, 0, 2, 0}};
  EXPECT_FALSE(c.judge(r));
  EXPECT_EQ(r.residual_drop, 1.0);
  EXPECT_TRUE(std::isinf(r.load_change));  // the windows are not full yet
  r.step = 2;
  r.residual[0] = 0.02;
  r.loads = {Coefficients{1.05, 0, 0, 0, 0, 0}, Coefficients{0, 0, 0, 0, 2.2, 0}};
  EXPECT_FALSE(c.judge(r));  // instance 1's Cm moved by 0.2
  EXPECT_EQ(r.residual_drop, 0.005);
  EXPECT_NEAR(r.load_change, 0.2, 1e-15);
  r.step = 3;
  r.loads = {Coefficients{1.06, 0, 0, 0, 0, 0}, Coefficients{0, 0, 0, 0, 2.25, 0}};
  EXPECT_TRUE(c.judge(r));
  EXPECT_NEAR(r.load_change, 0.05, 1e-15);
  EXPECT_EQ(c.first_residual(), 4.0);
  // A criterion set to 0 is off; both off, or a negative one, is refused.
  EXPECT_TRUE((ConvergenceTest{0.0, 0.1}.met(0.9, 0.05)));
  EXPECT_FALSE((ConvergenceTest{0.0, 0.1}.met(0.0, std::numeric_limits<double>::infinity())));
  EXPECT_THROW(Convergence({0.0, 0.0}, 2, 1), InputError);
  EXPECT_THROW(Convergence({-1.0, 0.1}, 2, 1), InputError);
  EXPECT_THROW(c.restore(1.0, {{}}), InputError);  // two instances, one window
}

// A stepper whose residual halves and whose CA settles as 2^-step: converged at the first
// step where both criteria hold, observers told of every step and of the last one.
class Halving final : public Stepper {
 public:
  StepRecord advance(long step) override {
    StepRecord r;
    r.residual[0] = std::ldexp(1.0, -static_cast<int>(step));
    r.loads = {Coefficients{1.0 + std::ldexp(1.0, -static_cast<int>(step)), 0, 0, 0, 0, 0}};
    return r;
  }
};
class Counter final : public StepObserver {
 public:
  void after_step(const StepRecord& r, bool last) override {
    steps.push_back(r.step);
    if (last) last_step = r.step;
  }
  std::vector<long> steps;
  long last_step = 0;
};

TEST(RunSteps, StopsAtTheFirstConvergedStepAndResumesWhereItStopped) {
  // drop ≤ 2^-10 from step 11 (first 2^-1); change over 3 steps 2^-(s-2) − 2^-s ≤ 2^-8 from s = 10.
  Halving stepper;
  Counter counter;
  StepObserver* const observers[] = {&counter};
  Convergence c({std::ldexp(1.0, -10), std::ldexp(1.0, -8) * 0.75}, 3, 1);
  const RunOutcome out = run_steps(stepper, c, 0, 100, observers);
  EXPECT_TRUE(out.converged);
  EXPECT_EQ(out.steps, 11);
  EXPECT_EQ(counter.steps.size(), 11u);
  EXPECT_EQ(counter.last_step, 11);

  // The same run stopped after step 6 and continued from its convergence state.
  Convergence first({std::ldexp(1.0, -10), std::ldexp(1.0, -8) * 0.75}, 3, 1);
  const RunOutcome part = run_steps(stepper, first, 0, 6);
  EXPECT_FALSE(part.converged);
  EXPECT_EQ(part.steps, 6);
  Convergence again({std::ldexp(1.0, -10), std::ldexp(1.0, -8) * 0.75}, 3, 1);
  again.restore(first.first_residual(), first.windows());
  const RunOutcome rest = run_steps(stepper, again, 6, 100);
  EXPECT_EQ(rest.steps, 11);
  EXPECT_EQ(rest.load_change, out.load_change);
  EXPECT_EQ(rest.residual_drop, out.residual_drop);
}

}  // namespace
}  // namespace dynstab::solver
