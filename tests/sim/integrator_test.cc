#include "common/sim/integrator.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "common/util/input_error.h"

namespace tcopt::sim {
namespace {

// y' = A y with A = [[-500.5, 499.5], [499.5, -500.5]]: eigenvalues -1 (vector (1, 1)) and
// -1000 (vector (1, -1)). From y0 = (2, 0): y = e^-t (1, 1) + e^-1000t (1, -1).
class StiffLinear : public OdeSystem {
 public:
  std::size_t size() const override { return 2; }
  bool derivatives(double, const double* y, double* ydot) override {
    ydot[0] = -500.5 * y[0] + 499.5 * y[1];
    ydot[1] = 499.5 * y[0] - 500.5 * y[1];
    return true;
  }
};

// x'' + 2 zeta omega x' + omega^2 x = 0 as (x, v).
class DampedOscillator : public OdeSystem {
 public:
  static constexpr double kOmega = 2.0 * M_PI * 5.0;  // rad/s
  static constexpr double kZeta = 0.05;
  std::size_t size() const override { return 2; }
  bool derivatives(double, const double* y, double* ydot) override {
    ydot[0] = y[1];
    ydot[1] = -2.0 * kZeta * kOmega * y[1] - kOmega * kOmega * y[0];
    return true;
  }
};

// dy/dt = 1, but the right-hand side turns non-finite after t = 0.5 s.
class TurnsNonFinite : public OdeSystem {
 public:
  std::size_t size() const override { return 1; }
  bool derivatives(double t, const double*, double* ydot) override {
    ydot[0] = t > 0.5 ? std::numeric_limits<double>::quiet_NaN() : 1.0;
    return true;
  }
};

// A right-hand side that refuses to evaluate beyond y = 1.
class RefusesBeyondOne : public OdeSystem {
 public:
  std::size_t size() const override { return 1; }
  bool derivatives(double, const double* y, double* ydot) override {
    ydot[0] = 1.0;
    return y[0] <= 1.0;
  }
};

// A slow right-hand side (2 ms per call) of a fast oscillation, for the wall-clock limit.
class Slow : public OdeSystem {
 public:
  std::size_t size() const override { return 2; }
  bool derivatives(double, const double* y, double* ydot) override {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    ydot[0] = y[1];
    ydot[1] = -1.0e4 * y[0];
    return true;
  }
};

TEST(IntegratorOptions, DefaultsAreValid) { EXPECT_NO_THROW(IntegratorOptions{}.validate()); }

TEST(IntegratorOptions, EachBadFieldIsNamed) {
  const auto field_of = [](IntegratorOptions o) {
    try {
      o.validate("case.solver");
    } catch (const InputError& e) {
      return e.field();
    }
    return std::string("(accepted)");
  };
  IntegratorOptions o;
  o.relative_tolerance = 0.0;
  EXPECT_EQ(field_of(o), "case.solver.relative_tolerance");
  o = {};
  o.relative_tolerance = std::nan("");
  EXPECT_EQ(field_of(o), "case.solver.relative_tolerance");
  o = {};
  o.absolute_tolerance = -1e-9;
  EXPECT_EQ(field_of(o), "case.solver.absolute_tolerance");
  o = {};
  o.max_step_s = -0.1;
  EXPECT_EQ(field_of(o), "case.solver.max_step_s");
  o = {};
  o.max_steps = 0;
  EXPECT_EQ(field_of(o), "case.solver.max_steps");
  o = {};
  o.wall_clock_limit_s = 0.0;
  EXPECT_EQ(field_of(o), "case.solver.wall_clock_limit_s");
  o = {};
  o.min_step_s = -1e-12;
  EXPECT_EQ(field_of(o), "case.solver.min_step_s");
  for (int order : {0, 6}) {
    o = {};
    o.max_order = order;
    EXPECT_EQ(field_of(o), "case.solver.max_order");
  }
  for (long long steps : {0LL, -1LL, 1'000'001LL}) {
    o = {};
    o.jacobian_max_age_steps = steps;
    EXPECT_EQ(field_of(o), "case.solver.jacobian_max_age_steps");
    o = {};
    o.linear_setup_max_age_steps = steps;
    EXPECT_EQ(field_of(o), "case.solver.linear_setup_max_age_steps");
  }
}

/// The stiff linear system from (2, 0) over 10 s at tolerances 1e-8 / 1e-10 with `options`'
/// age limits, against its exact solution y = (e^-t + e^-1000t, e^-t - e^-1000t); returns the
/// worst error of either component at the output times (steps growing with t) and, in
/// `statistics`, the integrator's counters.
double worst_error_on_stiff_system(IntegratorOptions options, IntegratorStatistics* statistics) {
  StiffLinear system;
  options.relative_tolerance = 1e-8;
  options.absolute_tolerance = 1e-10;
  Integrator integrator(system, std::vector<double>{2.0, 0.0}, 0.0, options);
  double worst = 0.0;
  for (double t = 0.001; t <= 10.0 + 1e-12; t += 0.001 * std::ceil(t / 0.05)) {
    const AdvanceResult step = integrator.advance_to(t);
    EXPECT_EQ(step.status, RunStatus::kOk) << "at t = " << t;
    if (step.status != RunStatus::kOk) return std::numeric_limits<double>::infinity();
    const double slow = std::exp(-t), fast = std::exp(-1000.0 * t);
    worst = std::max(worst, std::abs(integrator.state()[0] - (slow + fast)));
    worst = std::max(worst, std::abs(integrator.state()[1] - (slow - fast)));
  }
  *statistics = integrator.statistics();
  return worst;
}

TEST(Integrator, StiffLinearSystemMatchesItsExactSolution) {
  IntegratorStatistics statistics;
  const double worst = worst_error_on_stiff_system(IntegratorOptions{}, &statistics);
  // Local tolerance 1e-8 relative: the global error stays within a few hundred times that.
  EXPECT_LT(worst, 1e-6);
  // An explicit method is stable only for h < 2/1000 s, i.e. > 5000 steps over 10 s; BDF
  // follows the slow mode with far larger steps once the fast one has decayed.
  EXPECT_LT(statistics.steps, 1500);
  EXPECT_GT(statistics.rhs_evaluations, statistics.steps);
}

TEST(Integrator, DampedOscillatorMatchesItsExactSolution) {
  DampedOscillator system;
  IntegratorOptions options;
  options.relative_tolerance = 1e-9;
  options.absolute_tolerance = 1e-12;
  const std::vector<double> y0 = {1.0, 0.0};
  Integrator integrator(system, y0, 0.0, options);
  const double w = DampedOscillator::kOmega, z = DampedOscillator::kZeta;
  const double wd = w * std::sqrt(1.0 - z * z);
  double worst = 0.0;
  for (int i = 1; i <= 200; ++i) {
    const double t = 0.005 * i;  // 1 s: five periods, amplitude falls to e^-1.57
    ASSERT_EQ(integrator.advance_to(t).status, RunStatus::kOk);
    const double exact = std::exp(-z * w * t) * (std::cos(wd * t) + z * w / wd * std::sin(wd * t));
    worst = std::max(worst, std::abs(integrator.state()[0] - exact));
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_DOUBLE_EQ(integrator.time(), 1.0);
}

// The simulation's order limit (2) and CVODE's full BDF range (5, the default) both follow
// the exact solution; on a smooth solution the A-stable order 2 needs more steps for the same
// local tolerance, which is why the limit is a setting and not a constant.
TEST(Integrator, EveryOrderLimitFollowsTheDampedOscillator) {
  const double w = DampedOscillator::kOmega, z = DampedOscillator::kZeta;
  const double wd = w * std::sqrt(1.0 - z * z);
  long long steps[6] = {};
  for (int order : {2, 5}) {
    DampedOscillator system;
    IntegratorOptions options;
    options.relative_tolerance = 1e-9;
    options.absolute_tolerance = 1e-12;
    options.max_order = order;
    Integrator integrator(system, std::vector<double>{1.0, 0.0}, 0.0, options);
    double worst = 0.0;
    for (int i = 1; i <= 200; ++i) {
      const double t = 0.005 * i;
      ASSERT_EQ(integrator.advance_to(t).status, RunStatus::kOk) << "order " << order;
      const double exact =
          std::exp(-z * w * t) * (std::cos(wd * t) + z * w / wd * std::sin(wd * t));
      worst = std::max(worst, std::abs(integrator.state()[0] - exact));
    }
    EXPECT_LT(worst, 1e-5) << "order " << order;
    steps[order] = integrator.statistics().steps;
  }
  EXPECT_GT(steps[2], steps[5]);
}

// A Jacobian kept for many steps changes how often Newton's matrix is rebuilt, never the
// accuracy (the local error test does not use it): the stiff system still follows its exact
// solution, with fewer Jacobians than at CVODE's default age limit.
TEST(Integrator, LongLivedJacobianStillFollowsTheStiffSystem) {
  long long jacobians[2] = {};
  for (int k = 0; k < 2; ++k) {
    IntegratorOptions options;
    if (k == 1) {
      options.jacobian_max_age_steps = 500;
      options.linear_setup_max_age_steps = 100;
    }
    IntegratorStatistics statistics;
    EXPECT_LT(worst_error_on_stiff_system(options, &statistics), 1e-6)
        << "age limits " << options.jacobian_max_age_steps;
    jacobians[k] = statistics.jacobian_evaluations;
  }
  EXPECT_LT(jacobians[1], jacobians[0]);
}

TEST(Integrator, NonFiniteRightHandSideEndsWithSolverFailed) {
  TurnsNonFinite system;
  const std::vector<double> y0 = {0.0};
  Integrator integrator(system, y0, 0.0, IntegratorOptions{});
  const AdvanceResult result = integrator.advance_to(1.0);
  EXPECT_EQ(result.status, RunStatus::kSolverFailed);
  EXPECT_FALSE(result.message.empty());
  // It fails where the steps collapse against t = 0.5 (the smallest step), not after
  // creeping towards it for the whole step budget.
  EXPECT_LT(integrator.statistics().steps, 10'000);
  // It stays failed and says so again rather than continuing.
  EXPECT_EQ(integrator.advance_to(2.0).status, RunStatus::kSolverFailed);
}

TEST(Integrator, RefusedEvaluationEndsWithSolverFailed) {
  RefusesBeyondOne system;
  const std::vector<double> y0 = {0.0};
  Integrator integrator(system, y0, 0.0, IntegratorOptions{});
  EXPECT_EQ(integrator.advance_to(0.5).status, RunStatus::kOk);
  EXPECT_NEAR(integrator.state()[0], 0.5, 1e-9);
  EXPECT_EQ(integrator.advance_to(2.0).status, RunStatus::kSolverFailed);
}

TEST(Integrator, StepLimitEndsWithSolverFailed) {
  DampedOscillator system;
  IntegratorOptions options;
  options.max_steps = 20;
  const std::vector<double> y0 = {1.0, 0.0};
  Integrator integrator(system, y0, 0.0, options);
  const AdvanceResult result = integrator.advance_to(5.0);
  EXPECT_EQ(result.status, RunStatus::kSolverFailed);
  EXPECT_NE(result.message.find("step limit"), std::string::npos) << result.message;
  EXPECT_LE(integrator.statistics().steps, 20);
}

TEST(Integrator, WallClockLimitEndsWithTimeoutPromptly) {
  Slow system;
  IntegratorOptions options;
  options.wall_clock_limit_s = 0.1;
  const std::vector<double> y0 = {1.0, 0.0};
  Integrator integrator(system, y0, 0.0, options);
  const auto start = std::chrono::steady_clock::now();
  const AdvanceResult result = integrator.advance_to(100.0);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(result.status, RunStatus::kTimeout);
  // Overrun is bounded by one right-hand-side call (2 ms) plus bookkeeping.
  EXPECT_LT(elapsed, 0.5);
  EXPECT_GE(integrator.wall_time_s(), 0.1);
}

TEST(Integrator, TimeThatDoesNotAdvanceIsAFailureNotACrash) {
  DampedOscillator system;
  const std::vector<double> y0 = {1.0, 0.0};
  Integrator integrator(system, y0, 0.0, IntegratorOptions{});
  EXPECT_EQ(integrator.advance_to(0.0).status, RunStatus::kSolverFailed);
}

TEST(Integrator, RejectsInvalidOptionsAndWrongStateSize) {
  DampedOscillator system;
  IntegratorOptions bad;
  bad.absolute_tolerance = 0.0;
  const std::vector<double> y0 = {1.0, 0.0};
  EXPECT_THROW(Integrator(system, y0, 0.0, bad), InputError);
  const std::vector<double> short_state = {1.0};
  EXPECT_THROW(Integrator(system, short_state, 0.0, IntegratorOptions{}), std::invalid_argument);
}

}  // namespace
}  // namespace tcopt::sim
