// The parallel methods: Powell with parallel line searches (parallel_powell) and the
// asynchronous steady-state DE (async_de), on analytic problems with known minima.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "common/util/input_error.h"
#include "common/util/json_reader.h"
#include "optimise/optimiser.h"
#include "optimise/optimiser_json.h"
#include "tests/optimise/optimiser_test_support.h"

namespace tcopt::coordinator::test {
namespace {

/// Evaluates nothing until a batch is finished, and records how many points were handed
/// over and not yet finished at once: what a service's workers would have had to do.
class DeferredEvaluator : public AnalyticBatchEvaluator {
 public:
  using AnalyticBatchEvaluator::AnalyticBatchEvaluator;
  int parallelism() override { return workers; }
  std::int64_t start(const std::vector<std::vector<double>>& batch) override {
    outstanding += static_cast<int>(batch.size());
    most_outstanding = std::max(most_outstanding, outstanding);
    started.emplace(next, batch);
    return next++;
  }
  std::vector<Evaluation> finish(std::int64_t ticket) override {
    auto batch = started.at(ticket);
    started.erase(ticket);
    outstanding -= static_cast<int>(batch.size());
    return evaluate(batch);
  }
  int workers = 1;
  int outstanding = 0;
  int most_outstanding = 0;
  std::int64_t next = 1;
  std::map<std::int64_t, std::vector<std::vector<double>>> started;
};

OptimiserSettings parallel_powell(int points, int max_evaluations) {
  OptimiserSettings s;
  s.algorithm = Algorithm::kParallelPowell;
  s.parallel_points = points;
  s.max_evaluations = max_evaluations;
  return s;
}

TEST(ParallelPowell, IsTheOneDefaultMethod) {
  EXPECT_EQ(OptimisationSpec{}.settings.algorithm, Algorithm::kParallelPowell);
  EXPECT_EQ(OptimiserSettings{}.algorithm, Algorithm::kParallelPowell);
  EXPECT_EQ(algorithm_from_string("parallel_powell"), Algorithm::kParallelPowell);
  EXPECT_EQ(algorithm_from_string("powell"), Algorithm::kPowell);
}

TEST(ParallelPowell, FindsTheRosenbrockMinimumWithFullBatches) {
  for (int points : {2, 4}) {
    AnalyticBatchEvaluator evaluator(rosenbrock);
    EvaluationLog log;
    const OptimisationResult r =
        optimise(rosenbrock_problem(), parallel_powell(points, 2000), evaluator, log);
    report("parallel_powell B=" + std::to_string(points) + " rosenbrock", r, {1.0, 1.0});
    EXPECT_EQ(r.termination, Termination::kConverged);
    EXPECT_LT(distance(r.best.coefficients, {1.0, 1.0}), 1e-2);
    EXPECT_EQ(r.parallel_points, points);
    // The initial point alone, then batches of at most B points, most of them full.
    ASSERT_GT(evaluator.batch_sizes.size(), 2u);
    EXPECT_EQ(evaluator.batch_sizes.front(), 1u);
    std::size_t full = 0;
    for (std::size_t b : evaluator.batch_sizes) {
      EXPECT_LE(b, static_cast<std::size_t>(points));
      full += b == static_cast<std::size_t>(points);
    }
    EXPECT_GT(full, evaluator.batch_sizes.size() * 3 / 4);
  }
}

TEST(ParallelPowell, KeepsTheBoundThroughTheMovingPenalty) {
  AnalyticBatchEvaluator evaluator(shifted_quadratic);
  EvaluationLog log;
  const OptimisationResult r =
      optimise(bounded_quadratic_problem(), parallel_powell(2, 1000), evaluator, log);
  report("parallel_powell B=2 bounded quadratic", r, {1.0, -0.5});
  EXPECT_EQ(r.termination, Termination::kConverged);
  EXPECT_TRUE(r.feasible);
  EXPECT_LT(distance(r.best.coefficients, {1.0, -0.5}), 1e-3);
  EXPECT_LE(r.best.coefficients[0], 1.0 + 2.0 * 1e-4);
}

TEST(ParallelPowell, TakesTheEvaluatorsParallelismAndIsReproducible) {
  std::vector<std::vector<double>> first;
  for (int run = 0; run < 2; ++run) {
    DeferredEvaluator evaluator(rosenbrock);
    evaluator.workers = 3;
    EvaluationLog log;
    const OptimisationResult r =
        optimise(rosenbrock_problem(), parallel_powell(0, 60), evaluator, log);
    EXPECT_EQ(r.parallel_points, 3);
    EXPECT_EQ(r.termination, Termination::kEvaluationLimit);
    EXPECT_EQ(r.evaluations, 60);
    for (std::size_t b : evaluator.batch_sizes) EXPECT_LE(b, 3u);
    if (run == 0)
      first = evaluator.points;
    else
      EXPECT_EQ(evaluator.points, first);
  }
}

// A valley of slope 1 along (1, 1) whose walls rise a million times faster across it:
// (u - 1)^2 + 1e6 v^2, u = (x0 + x1) / sqrt 2, v = (x0 - x1) / sqrt 2, minimum 0 at
// (1, 1) / sqrt 2. From the origin, on the valley's floor, a step along either axis climbs
// the wall: the best one is 1.4e-6, far below the x tolerance, so the axes' line searches
// stop at once (as on the seed route's QF7 in A9 and A7, docs/optimiser.md "Restarts").
std::map<std::string, double> steep_valley(const std::vector<double>& x) {
  const double u = (x[0] + x[1]) / std::sqrt(2.0), v = (x[0] - x[1]) / std::sqrt(2.0);
  return {{"f", (u - 1.0) * (u - 1.0) + 1e6 * v * v}};
}

TEST(ParallelPowell, ARestartAlongAModelsDirectionsLeavesAStalledValley) {
  const OptimisationProblem problem = box_problem({-2.0, -2.0}, {2.0, 2.0}, {0.0, 0.0});
  const std::vector<double> minimum = {1.0 / std::sqrt(2.0), 1.0 / std::sqrt(2.0)};
  OptimiserSettings without = parallel_powell(2, 400);
  without.max_restarts = 0;
  AnalyticBatchEvaluator a(steep_valley);
  EvaluationLog log_a;
  const OptimisationResult stalled = optimise(problem, without, a, log_a);
  report("parallel_powell B=2 steep valley, no restarts", stalled, minimum);
  EXPECT_EQ(stalled.termination, Termination::kConverged);
  EXPECT_GT(stalled.best.penalised, 0.9);  // stayed near the origin
  AnalyticBatchEvaluator b(steep_valley);
  EvaluationLog log_b;
  const OptimisationResult restarted = optimise(problem, parallel_powell(2, 400), b, log_b);
  report("parallel_powell B=2 steep valley, restarts", restarted, minimum);
  EXPECT_EQ(restarted.termination, Termination::kConverged);
  EXPECT_LT(restarted.best.penalised, 1e-6);
  EXPECT_LT(distance(restarted.best.coefficients, minimum), 1e-3);
  EXPECT_NE(restarted.message.find("restart"), std::string::npos) << restarted.message;
  // The model's probes go out as batches of the workers' size too.
  for (std::size_t size : b.batch_sizes) EXPECT_LE(size, 2u);
}

TEST(ParallelPowell, RestartsThatRunOutWhileStillGainingAreNotConvergence) {
  // In the steep valley the first restart gains almost all of f = 1: with one restart allowed
  // the search was still descending when it stopped, so it reports restart_limit.
  const OptimisationProblem problem = box_problem({-2.0, -2.0}, {2.0, 2.0}, {0.0, 0.0});
  OptimiserSettings s = parallel_powell(2, 400);
  s.max_restarts = 1;
  s.global_samples = 0;
  AnalyticBatchEvaluator evaluator(steep_valley);
  EvaluationLog log;
  const OptimisationResult r = optimise(problem, s, evaluator, log);
  EXPECT_EQ(r.termination, Termination::kRestartLimit) << r.message;
  EXPECT_EQ(to_string(r.termination), "restart_limit");
  EXPECT_NE(r.message.find("restart limit 1 reached"), std::string::npos) << r.message;
  EXPECT_LT(r.evaluations, 400);
}

TEST(ParallelPowell, RestartsEndWhenOneGainsLessThanTheTolerance) {
  // A plain bowl: the first convergence is the minimum, so the first restart gains nothing
  // and is the last.
  AnalyticBatchEvaluator evaluator(shifted_quadratic);
  EvaluationLog log;
  const OptimisationProblem problem = box_problem({-4.0, -4.0}, {4.0, 4.0}, {0.0, 0.0});
  const OptimisationResult r = optimise(problem, parallel_powell(2, 1000), evaluator, log);
  EXPECT_EQ(r.termination, Termination::kConverged);
  EXPECT_NE(r.message.find("1 restart(s)"), std::string::npos) << r.message;
  EXPECT_LT(distance(r.best.coefficients, {2.0, -0.5}), 1e-3);
}

TEST(ParallelPowell, RestartSettingsOutOfRangeAreRefusedWithTheirField) {
  OptimiserSettings s;
  s.max_restarts = -1;
  try {
    s.validate();
    FAIL() << "max_restarts -1 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("optimiser.max_restarts"), std::string::npos);
  }
  s.max_restarts = 101;
  EXPECT_THROW(s.validate(), InputError);
  s.max_restarts = 3;
  s.restart_tolerance = 1.0;
  try {
    s.validate();
    FAIL() << "restart_tolerance 1 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("optimiser.restart_tolerance"), std::string::npos);
  }
  s.restart_tolerance = -1e-3;
  EXPECT_THROW(s.validate(), InputError);
  const nlohmann::json good = {{"max_restarts", 0}, {"restart_tolerance", 0.01}};
  JsonReader good_reader(good, "optimiser");
  const OptimiserSettings parsed = parse_optimiser_settings(good_reader);
  EXPECT_EQ(parsed.max_restarts, 0);
  EXPECT_EQ(parsed.restart_tolerance, 0.01);
  const nlohmann::json bad = {{"max_restarts", 1000}};
  JsonReader bad_reader(bad, "optimiser");
  EXPECT_THROW(parse_optimiser_settings(bad_reader), InputError);
}

// Two basins: a wide bowl with its minimum 0 at (-1, -1) and a narrow dip of depth 0.6 at
// (1, 1), the start. At the start the dip's walls are steeper than the bowl's slope, so a
// local search ends in the dip at f = 1 - 0.6 = 0.4, as the seed's Fig. 3 case stays in the
// basin of its initial curve (docs/optimiser.md, "Global phase").
std::map<std::string, double> dip_and_bowl(const std::vector<double>& x) {
  const double bowl = ((x[0] + 1.0) * (x[0] + 1.0) + (x[1] + 1.0) * (x[1] + 1.0)) / 8.0;
  const double dip2 = (x[0] - 1.0) * (x[0] - 1.0) + (x[1] - 1.0) * (x[1] - 1.0);
  return {{"f", bowl - 0.6 * std::exp(-dip2 / 0.05)}};
}

TEST(ParallelPowell, TheGlobalPhaseLeavesTheFirstBasin) {
  const OptimisationProblem problem = box_problem({-2.0, -2.0}, {2.0, 2.0}, {1.0, 1.0});
  OptimiserSettings local_only = parallel_powell(2, 600);
  local_only.global_samples = 0;
  AnalyticBatchEvaluator a(dip_and_bowl);
  EvaluationLog log_a;
  const OptimisationResult stuck = optimise(problem, local_only, a, log_a);
  report("parallel_powell B=2 dip and bowl, no global phase", stuck, {-1.0, -1.0});
  EXPECT_EQ(stuck.termination, Termination::kConverged);
  EXPECT_GT(stuck.best.penalised, 0.3);  // in the dip
  EXPECT_LT(distance(stuck.best.coefficients, {1.0, 1.0}), 0.1);

  OptimiserSettings global = parallel_powell(2, 600);
  global.global_samples = 16;
  AnalyticBatchEvaluator b(dip_and_bowl);
  EvaluationLog log_b;
  const OptimisationResult found = optimise(problem, global, b, log_b);
  report("parallel_powell B=2 dip and bowl, global phases of 16", found, {-1.0, -1.0});
  EXPECT_EQ(found.termination, Termination::kConverged);
  EXPECT_LT(found.best.penalised, 1e-6);
  EXPECT_LT(distance(found.best.coefficients, {-1.0, -1.0}), 1e-2);
  EXPECT_NE(found.message.find("global phase(s): "), std::string::npos) << found.message;
  // The first local run is the same as without the phase, point for point; the phase's
  // points go out in batches of the workers' size.
  ASSERT_GT(b.points.size(), a.points.size());
  EXPECT_TRUE(std::equal(a.points.begin(), a.points.end(), b.points.begin()));
  for (std::size_t size : b.batch_sizes) EXPECT_LE(size, 2u);
}

TEST(ParallelPowell, TheGlobalPhaseKeepsToTheCoefficientConstraints) {
  // Only x0 + x1 <= -1 is allowed: every quasi-random point evaluated lies inside it.
  OptimisationProblem problem = box_problem({-2.0, -2.0}, {2.0, 2.0}, {-1.0, -1.0});
  problem.coefficient_constraints.push_back(
      {"sum", [](const std::vector<double>& x) { return x[0] + x[1] + 1.0; }, 1.0});
  OptimiserSettings s = parallel_powell(2, 400);
  s.global_samples = 8;
  AnalyticBatchEvaluator evaluator(shifted_quadratic);
  EvaluationLog log;
  const OptimisationResult r = optimise(problem, s, evaluator, log);
  bool any_global = false;
  for (const LogEntry& e : log.entries()) {
    if (e.tag.phase != "global") continue;
    any_global = true;
    EXPECT_LE(e.coefficients[0] + e.coefficients[1], -1.0 + 1e-12);
  }
  EXPECT_TRUE(any_global);
  EXPECT_TRUE(r.feasible);
}

TEST(ParallelPowell, GlobalPhaseSettingsOutOfRangeAreRefusedWithTheirField) {
  OptimiserSettings s;
  s.global_samples = 4097;
  try {
    s.validate();
    FAIL() << "global_samples 4097 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("optimiser.global_samples"), std::string::npos);
  }
  s.global_samples = -1;
  EXPECT_THROW(s.validate(), InputError);
  s.global_samples = 16;
  s.global_starts = 0;
  try {
    s.validate();
    FAIL() << "global_starts 0 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("optimiser.global_starts"), std::string::npos);
  }
  const nlohmann::json bad = {{"global_samples", 5000}};
  JsonReader bad_reader(bad, "optimiser");
  EXPECT_THROW(parse_optimiser_settings(bad_reader), InputError);
  const nlohmann::json good = {{"global_samples", 0}, {"global_starts", 2}};
  JsonReader good_reader(good, "optimiser");
  const OptimiserSettings parsed = parse_optimiser_settings(good_reader);
  EXPECT_EQ(parsed.global_samples, 0);
  EXPECT_EQ(parsed.global_starts, 2);
}

OptimiserSettings async_de(int points, int population, int max_evaluations) {
  OptimiserSettings s;
  s.algorithm = Algorithm::kAsyncDe;
  s.parallel_points = points;
  s.population_size = population;
  s.max_evaluations = max_evaluations;
  return s;
}

TEST(AsyncDe, KeepsFourTimesPointsInEvaluationAndApproachesTheMinimum) {
  DeferredEvaluator evaluator(shifted_quadratic);
  EvaluationLog log;
  const OptimisationResult r =
      optimise(bounded_quadratic_problem(), async_de(2, 16, 600), evaluator, log);
  report("async_de 2 points, population 16, bounded quadratic", r, {1.0, -0.5});
  EXPECT_EQ(r.evaluations, 600);
  EXPECT_EQ(r.termination, Termination::kEvaluationLimit);
  EXPECT_EQ(evaluator.most_outstanding, 8);
  // One point per submission: no batch, no barrier.
  for (std::size_t b : evaluator.batch_sizes) EXPECT_EQ(b, 1u);
  EXPECT_EQ(log.entries().front().coefficients, bounded_quadratic_problem().initial);
  // Every point inside the box, the best within 1 % of the width of the bound minimum.
  for (const auto& e : log.entries()) {
    EXPECT_GE(e.coefficients[0], -1.0);
    EXPECT_LE(e.coefficients[0], 1.0);
  }
  EXPECT_LT(distance(r.best.coefficients, {1.0, -0.5}), 0.02);
}

TEST(AsyncDe, IsReproducibleWithAFixedSeedWhateverTheCompletionOrder) {
  // The deferred evaluator computes at finish; a synchronous one at start: the timing of
  // the results differs completely, the run must not.
  DeferredEvaluator deferred(rosenbrock);
  AnalyticBatchEvaluator synchronous(rosenbrock);
  EvaluationLog a, b;
  const OptimisationResult ra = optimise(rosenbrock_problem(), async_de(3, 12, 200), deferred, a);
  const OptimisationResult rb =
      optimise(rosenbrock_problem(), async_de(3, 12, 200), synchronous, b);
  EXPECT_EQ(deferred.points, synchronous.points);
  EXPECT_EQ(ra.best.coefficients, rb.best.coefficients);
  // Another seed, another run.
  AnalyticBatchEvaluator other(rosenbrock);
  EvaluationLog c;
  OptimiserSettings s = async_de(3, 12, 200);
  s.seed = 2;
  (void)optimise(rosenbrock_problem(), s, other, c);
  EXPECT_NE(other.points, synchronous.points);
}

/// A DeferredEvaluator that says some results are already in (ready) and records how the
/// trials were grouped into submissions (start_many).
class GroupingEvaluator : public DeferredEvaluator {
 public:
  using DeferredEvaluator::DeferredEvaluator;
  std::vector<std::int64_t> start_many(
      const std::vector<std::vector<std::vector<double>>>& batches) override {
    group_sizes.push_back(batches.size());
    return BatchEvaluator::start_many(batches);
  }
  // Two results in three are in when asked: the others make the optimiser wait.
  bool ready(std::int64_t ticket) override { return started.contains(ticket) && ticket % 3 != 0; }
  std::vector<std::size_t> group_sizes;
};

TEST(AsyncDe, SubmitsTheTrialsDrawnWhileResultsWaitTogetherAndStaysTheSameRun) {
  GroupingEvaluator grouping(rosenbrock);
  AnalyticBatchEvaluator synchronous(rosenbrock);
  EvaluationLog a, b;
  const OptimisationResult ra = optimise(rosenbrock_problem(), async_de(3, 12, 200), grouping, a);
  const OptimisationResult rb =
      optimise(rosenbrock_problem(), async_de(3, 12, 200), synchronous, b);
  // The same points in the same order as one submission per trial gives.
  EXPECT_EQ(grouping.points, synchronous.points);
  EXPECT_EQ(ra.best.coefficients, rb.best.coefficients);
  ASSERT_FALSE(grouping.group_sizes.empty());
  // The first submission holds all 12 trials in evaluation; later ones the trials drawn
  // for the results that were in (up to three: two ready, then the one waited for).
  EXPECT_EQ(grouping.group_sizes.front(), 12u);
  std::size_t trials = 0;
  for (std::size_t g : grouping.group_sizes) trials += g;
  EXPECT_EQ(trials, 200u);
  EXPECT_LT(grouping.group_sizes.size(), trials / 2);
  EXPECT_EQ(grouping.most_outstanding, 12);
  for (std::size_t n : grouping.batch_sizes) EXPECT_EQ(n, 1u);
}

TEST(AsyncDe, RefusesTooSmallAPopulationOrBudget) {
  OptimiserSettings s = async_de(2, 4, 100);
  EXPECT_THROW(s.validate(), InputError);
  s = async_de(2, 16, 10);
  EXPECT_THROW(s.validate(), InputError);
  s = async_de(-1, 16, 100);
  EXPECT_THROW(s.validate(), InputError);
}

}  // namespace
}  // namespace tcopt::coordinator::test
