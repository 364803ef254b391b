// parallel_powell's bounded evaluations (docs/optimiser.md, "Bounded evaluations") on
// Rosenbrock reported as "QF7": an evaluator that stops a run above the bound (returning a
// lower bound, status bounded) and one that ignores bounds (full values) must give the same
// search, point for point, since a point above the bound counts only as "worse".
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>

#include "common/util/input_error.h"
#include "optimise/conditions_batch_evaluator.h"
#include "optimise/optimiser.h"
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
      if (e.status != sim::RunStatus::kOk) continue;  // derailed before the bound was passed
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

/// How many entries of `log` are bounded, checking each: logged as failed, status bounded, its
/// lower bound as the objective and no better than the run's best.
int bounded_entries(const EvaluationLog& log, const OptimisationResult& run) {
  int bounded = 0;
  for (const LogEntry& e : log.entries()) {
    if (!e.bounded) continue;
    ++bounded;
    EXPECT_TRUE(e.failed);
    EXPECT_EQ(e.status, sim::RunStatus::kBounded);
    EXPECT_GT(e.objectives.front(), run.best.objectives.front());
  }
  return bounded;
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
    EXPECT_EQ(bounded_entries(stopping_log, a), stopping.stopped);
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

TEST(BoundedEvaluations, OverConditionsStoppedAndFullRunsGiveTheSameSearch) {
  // Rosenbrock as the fast train's QF7, a shifted copy as the slow train's: each condition's
  // jobs get their own bound from the aggregate's, and stopping them changes nothing.
  auto slow_values = [](const std::vector<double>& x) {
    return std::map<std::string, double>{{"QF7", 1.0 + rosenbrock({x[0] - 0.2, x[1]}).at("f")}};
  };
  const std::vector<ConditionWeight> conditions = {{"fast", 0.5}, {"slow", 0.3}};
  // Shares 0.625 and 0.375: the median is bounded through the fast train's jobs only (the slow
  // train's share does not reach 1 - 0.5), the cvar through both.
  struct Mode {
    AggregateRule rule;
    bool slow_bounded;
  };
  for (const Mode& m :
       {Mode{{ConditionAggregate::kWeightedSum}, true}, Mode{{ConditionAggregate::kMax}, true},
        Mode{{ConditionAggregate::kCvar, 0.5}, true},
        Mode{{ConditionAggregate::kQuantile, 0.5}, false}}) {
    SCOPED_TRACE(describe(m.rule));
    const AggregateRule& mode = m.rule;
    StoppingEvaluator stopping_fast(rosenbrock_as_qf7), stopping_slow(slow_values);
    FullEvaluator full_fast(rosenbrock_as_qf7), full_slow(slow_values);
    const std::vector<double> start = qf7_rosenbrock().initial;
    ConditionsBatchEvaluator stopping(conditions, mode, {&stopping_fast, &stopping_slow}, start);
    ConditionsBatchEvaluator full(conditions, mode, {&full_fast, &full_slow}, start);
    EvaluationLog stopping_log, full_log;
    const OptimisationResult a = optimise(qf7_rosenbrock(), settings(2), stopping, stopping_log);
    const OptimisationResult b = optimise(qf7_rosenbrock(), settings(2), full, full_log);
    EXPECT_GT(stopping_fast.stopped + stopping_slow.stopped, 10);
    EXPECT_EQ(stopping_slow.bounds.empty(), !m.slow_bounded);
    EXPECT_EQ(stopping_fast.points, full_fast.points);
    EXPECT_EQ(stopping_slow.points, full_slow.points);
    EXPECT_EQ(a.best.coefficients, b.best.coefficients);
    EXPECT_EQ(a.best.objectives, b.best.objectives);
    EXPECT_EQ(a.termination, Termination::kConverged);
    EXPECT_FALSE(a.best.bounded);
    EXPECT_GT(bounded_entries(stopping_log, a), 0);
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

// async_de's bounded trials (docs/optimiser.md, "async_de"): each trial is sent bounded at its
// slot's member's value. Whether the evaluator stops a trial above it, runs it in full, or
// holds the trials back and takes them in one submission with a bound each, the run is the
// same, point for point; a trial that is stopped or failed never becomes a member.

/// Holds every batch until it is finished (bounded ones with their own bound), and says two
/// results in three are in when asked, so trials drawn meanwhile are grouped.
class DeferredStoppingEvaluator : public StoppingEvaluator {
 public:
  using StoppingEvaluator::StoppingEvaluator;
  std::int64_t start(const std::vector<std::vector<double>>& batch) override {
    return start_many({batch}).front();
  }
  std::vector<std::int64_t> start_many(
      const std::vector<std::vector<std::vector<double>>>& batches) override {
    return start_many_bounded(batches, std::vector<std::optional<ValueBound>>(batches.size()));
  }
  std::vector<std::int64_t> start_many_bounded(
      const std::vector<std::vector<std::vector<double>>>& batches,
      const std::vector<std::optional<ValueBound>>& bounds) override {
    submissions.push_back(batches.size());
    std::vector<std::int64_t> tickets;
    for (std::size_t i = 0; i < batches.size(); ++i) {
      held.emplace(next, std::pair{batches[i], bounds[i]});
      tickets.push_back(next++);
    }
    return tickets;
  }
  std::vector<Evaluation> finish(std::int64_t ticket) override {
    const auto [batch, bound] = held.at(ticket);
    held.erase(ticket);
    return bound ? evaluate_bounded(batch, *bound) : evaluate(batch);
  }
  bool ready(std::int64_t ticket) override { return held.contains(ticket) && ticket % 3 != 0; }
  std::vector<std::size_t> submissions;

 private:
  std::map<std::int64_t, std::pair<std::vector<std::vector<double>>, std::optional<ValueBound>>>
      held;
  std::int64_t next = 1;
};

OptimiserSettings async_de_settings() {
  OptimiserSettings s;
  s.algorithm = Algorithm::kAsyncDe;
  s.parallel_points = 2;
  s.population_size = 12;
  s.max_evaluations = 300;
  return s;
}

TEST(BoundedEvaluations, AsyncDeStoppedAndFullRunsGiveTheSameSearch) {
  // Part of the box derails (a failed run, its failure value), as some curves do.
  const auto derails = [](const std::vector<double>& x) { return x[0] > 1.5; };
  StoppingEvaluator stopping(rosenbrock_as_qf7, derails);
  DeferredStoppingEvaluator deferred(rosenbrock_as_qf7, derails);
  FullEvaluator full(rosenbrock_as_qf7, derails);
  EvaluationLog stopping_log, deferred_log, full_log;
  const OptimisationResult a =
      optimise(qf7_rosenbrock(), async_de_settings(), stopping, stopping_log);
  const OptimisationResult b =
      optimise(qf7_rosenbrock(), async_de_settings(), deferred, deferred_log);
  const OptimisationResult c = optimise(qf7_rosenbrock(), async_de_settings(), full, full_log);
  report("async_de bounded P=2 population 12 rosenbrock", a, {1.0, 1.0});
  // Every trial after the initial population went bounded, and many were stopped.
  EXPECT_EQ(stopping.bounds.size(), 300u - 12u);
  EXPECT_GT(stopping.stopped, 100);
  EXPECT_EQ(deferred.bounds.size(), stopping.bounds.size());
  EXPECT_EQ(deferred.stopped, stopping.stopped);
  for (const ValueBound& bound : stopping.bounds) {
    EXPECT_EQ(bound.value, "QF7");
    EXPECT_TRUE(std::isfinite(bound.above));
    EXPECT_GE(bound.above, 0.0);
  }
  // The bounds differ from trial to trial, and trials with different bounds shared a
  // submission (fewer submissions than trials).
  std::set<double> aboves;
  for (const ValueBound& v : stopping.bounds) aboves.insert(v.above);
  EXPECT_GT(aboves.size(), 10u);
  EXPECT_LT(deferred.submissions.size(), 300u / 2);
  EXPECT_EQ(stopping.points, full.points);
  EXPECT_EQ(deferred.points, full.points);
  EXPECT_EQ(a.best.coefficients, c.best.coefficients);
  EXPECT_EQ(b.best.coefficients, c.best.coefficients);
  EXPECT_EQ(a.best.objectives, c.best.objectives);
  EXPECT_EQ(a.evaluations, 300);
  EXPECT_FALSE(a.best.bounded);
  EXPECT_FALSE(a.best.failed);
  EXPECT_LT(distance(a.best.coefficients, {1.0, 1.0}), 0.2);
  int bounded = 0;
  for (const LogEntry& e : stopping_log.entries()) {
    if (!e.bounded) continue;
    ++bounded;
    EXPECT_TRUE(e.failed);
    EXPECT_GT(e.objectives.front(), a.best.objectives.front());
  }
  EXPECT_EQ(bounded, stopping.stopped);
}

TEST(BoundedEvaluations, AsyncDePopulationBoundMarginStopsMoreAndKeepsTheSameSearch) {
  // Bounded also at the population's best + 0.5 |best|: a greedier search, the same one
  // whether the trials above the bound are stopped or run in full.
  OptimiserSettings s = async_de_settings();
  s.population_bound_margin = 9.0;
  StoppingEvaluator stopping(rosenbrock_as_qf7), member_only(rosenbrock_as_qf7);
  FullEvaluator full(rosenbrock_as_qf7);
  EvaluationLog a_log, b_log, c_log;
  const OptimisationResult a = optimise(qf7_rosenbrock(), s, stopping, a_log);
  const OptimisationResult b = optimise(qf7_rosenbrock(), s, full, b_log);
  (void)optimise(qf7_rosenbrock(), async_de_settings(), member_only, c_log);
  report("async_de bounded P=2 population 12 rosenbrock, population_bound_margin 9", a, {1.0, 1.0});
  EXPECT_EQ(stopping.points, full.points);
  EXPECT_EQ(a.best.coefficients, b.best.coefficients);
  EXPECT_NE(stopping.points, member_only.points);
  EXPECT_GT(stopping.stopped, member_only.stopped);
  ASSERT_EQ(stopping.bounds.size(), member_only.bounds.size());
  EXPECT_FALSE(a.best.failed);
  s.population_bound_margin = -0.1;
  EXPECT_THROW(s.validate(), InputError);
  s.population_bound_margin = 1001.0;
  EXPECT_THROW(s.validate(), InputError);
}

TEST(BoundedEvaluations, AsyncDeOffSendsNoBounds) {
  StoppingEvaluator stopping(rosenbrock_as_qf7);
  OptimiserSettings s = async_de_settings();
  s.bounded_evaluations = false;
  EvaluationLog log;
  (void)optimise(qf7_rosenbrock(), s, stopping, log);
  EXPECT_TRUE(stopping.bounds.empty());
  EXPECT_EQ(stopping.stopped, 0);
}

}  // namespace
}  // namespace tcopt::coordinator::test
