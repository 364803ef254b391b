// parallel_powell's bounded evaluations (docs/optimiser.md, "Bounded evaluations") on
// Rosenbrock reported as "QF7": an evaluator that stops a run above the bound (returning a
// lower bound, status bounded) and one that ignores bounds (full values) must give the same
// search, point for point, since a point above the bound counts only as "worse".
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/util/input_error.h"
#include "coordinator/optimise/optimiser.h"
#include "tests/optimise/optimiser_test_support.h"

namespace tcopt::coordinator::test {
namespace {

std::map<std::string, double> rosenbrock_as_qf7(const std::vector<double>& x) {
  return {{"QF7", rosenbrock(x).at("f")}};
}

OptimisationProblem qf7_rosenbrock() {
  OptimisationProblem p = rosenbrock_problem();
  p.objectives = {single_value_objective("QF7")};
  return p;
}

/// Honours bounds as a simulation does: a value above the bound comes back as status bounded
/// with a lower bound between the bound and the value (where an integral would have passed
/// it), and the bounds received are recorded.
class StoppingEvaluator : public AnalyticBatchEvaluator {
 public:
  using AnalyticBatchEvaluator::AnalyticBatchEvaluator;
  int parallelism() override { return workers; }
  std::vector<Evaluation> evaluate_bounded(const std::vector<std::vector<double>>& batch,
                                           const ValueBound& bound) override {
    bounds.push_back(bound);
    std::vector<Evaluation> out = evaluate(batch);
    for (Evaluation& e : out) {
      const double f = e.values.at(bound.value);
      if (f > bound.above) {
        e.status = sim::RunStatus::kBounded;
        e.values[bound.value] = bound.above + 0.25 * (f - bound.above);
        e.message = "bounded";
        ++stopped;
      }
    }
    return out;
  }
  int workers = 1;
  int stopped = 0;
  std::vector<ValueBound> bounds;
};

/// Ignores bounds (the BatchEvaluator default: full values), parallelism as given.
class FullEvaluator : public AnalyticBatchEvaluator {
 public:
  using AnalyticBatchEvaluator::AnalyticBatchEvaluator;
  int parallelism() override { return workers; }
  int workers = 1;
};

OptimiserSettings settings(int points) {
  OptimiserSettings s;
  s.algorithm = Algorithm::kParallelPowell;
  s.parallel_points = points;
  s.max_evaluations = 2000;
  return s;
}

TEST(BoundedEvaluations, StoppedAndFullRunsGiveTheSameSearch) {
  for (int points : {2, 3}) {
    StoppingEvaluator stopping(rosenbrock_as_qf7);
    FullEvaluator full(rosenbrock_as_qf7);
    EvaluationLog stopping_log, full_log;
    const OptimisationResult a =
        optimise(qf7_rosenbrock(), settings(points), stopping, stopping_log);
    const OptimisationResult b = optimise(qf7_rosenbrock(), settings(points), full, full_log);
    report("parallel_powell bounded B=" + std::to_string(points) + " rosenbrock", a, {1.0, 1.0});
    // The bounds were sent and cut runs short, so the test exercises them.
    ASSERT_FALSE(stopping.bounds.empty());
    EXPECT_GT(stopping.stopped, 10);
    for (const ValueBound& bound : stopping.bounds) {
      EXPECT_EQ(bound.value, "QF7");
      EXPECT_TRUE(std::isfinite(bound.above));
      EXPECT_GE(bound.above, 0.0);
    }
    EXPECT_EQ(stopping.points, full.points);
    EXPECT_EQ(a.best.coefficients, b.best.coefficients);
    EXPECT_EQ(a.best.objectives, b.best.objectives);
    EXPECT_EQ(a.evaluations, b.evaluations);
    EXPECT_EQ(a.termination, Termination::kConverged);
    EXPECT_LT(distance(a.best.coefficients, {1.0, 1.0}), 1e-2);
    EXPECT_FALSE(a.best.bounded);
    EXPECT_FALSE(a.best.failed);
    // Bounded entries are logged as failed with their lower bound as the objective, and no
    // bounded entry is better than the best.
    int bounded = 0;
    for (const LogEntry& e : stopping_log.entries()) {
      if (!e.bounded) continue;
      ++bounded;
      EXPECT_TRUE(e.failed);
      EXPECT_EQ(e.status, sim::RunStatus::kBounded);
      EXPECT_GT(e.objectives.front(), a.best.objectives.front());
    }
    EXPECT_EQ(bounded, stopping.stopped);
  }
}

TEST(BoundedEvaluations, OffSendsNoBounds) {
  StoppingEvaluator stopping(rosenbrock_as_qf7);
  OptimiserSettings s = settings(2);
  s.bounded_evaluations = false;
  EvaluationLog log;
  const OptimisationResult r = optimise(qf7_rosenbrock(), s, stopping, log);
  EXPECT_TRUE(stopping.bounds.empty());
  EXPECT_EQ(r.termination, Termination::kConverged);
  EXPECT_LT(distance(r.best.coefficients, {1.0, 1.0}), 1e-2);
}

TEST(BoundedEvaluations, NoBoundForAnObjectiveASimulationCannotBound) {
  // "f" is not a QF, and a weighted sum of two QFs is not one QF: nothing is sent.
  for (const Objective& objective :
       {single_value_objective("f"), Objective{{{"QF7", 1.0}, {"QF2", 2.0}}, 1e6},
        Objective{{{"QF7", -1.0}}, 1e6}}) {
    StoppingEvaluator stopping([](const std::vector<double>& x) {
      const double f = rosenbrock(x).at("f");
      return std::map<std::string, double>{{"f", f}, {"QF7", f}, {"QF2", 0.0}};
    });
    OptimisationProblem p = rosenbrock_problem();
    p.objectives = {objective};
    EvaluationLog log;
    OptimiserSettings s = settings(2);
    s.max_evaluations = 200;
    (void)optimise(p, s, stopping, log);
    EXPECT_TRUE(stopping.bounds.empty()) << objective.label();
  }
}

TEST(BoundedEvaluations, OneAndTwoWorkersRunTheSameSearchByDefault) {
  // parallel_points 0 is max(2, the workers) for parallel_powell: 1 and 2 workers take 2.
  std::vector<std::vector<double>> first;
  std::vector<double> first_best;
  for (int workers : {1, 2}) {
    StoppingEvaluator evaluator(rosenbrock_as_qf7);
    evaluator.workers = workers;
    EvaluationLog log;
    const OptimisationResult r = optimise(qf7_rosenbrock(), settings(0), evaluator, log);
    EXPECT_EQ(r.parallel_points, 2);
    if (workers == 1) {
      first = evaluator.points;
      first_best = r.best.objectives;
    } else {
      EXPECT_EQ(evaluator.points, first);
      EXPECT_EQ(r.best.objectives, first_best);
    }
  }
}

TEST(BoundedEvaluations, BoundMarginIsValidated) {
  OptimiserSettings s = settings(2);
  for (double bad : {-0.1, 1001.0, std::numeric_limits<double>::quiet_NaN()}) {
    s.bound_margin = bad;
    EXPECT_THROW(s.validate(), InputError) << bad;
  }
  s.bound_margin = 0.0;
  EXPECT_NO_THROW(s.validate());
}

}  // namespace
}  // namespace tcopt::coordinator::test
