// Objectives over operating conditions: aggregation of normalised QFs against hand-computed
// values, one job per point and condition, and a candidate made infeasible by one condition.
#include <gtest/gtest.h>

#include <cmath>

#include "common/util/input_error.h"
#include "optimise/condition_aggregate.h"
#include "optimise/conditions_batch_evaluator.h"
#include "optimise/optimiser_json.h"
#include "tests/optimise/optimiser_test_support.h"

namespace tcopt::coordinator::test {
namespace {

Evaluation run(std::map<std::string, double> values) {
  Evaluation e;
  e.coefficients = {0.1, 0.2};
  e.values = std::move(values);
  return e;
}

const std::vector<ConditionWeight> kTwo = {{"fast", 0.5}, {"slow", 0.3}};

TEST(ConditionAggregate, WeightedSumAndMaxOfNormalisedQfs) {
  const std::vector<std::map<std::string, double>> references = {
      {{"QF7", 0.04}, {"QF2", 2.0}, {"a_mps2", 1.3}}, {{"QF7", 0.01}, {"QF2", 4.0}}};
  const std::vector<Evaluation> runs = {run({{"QF7", 0.03}, {"QF2", 1.0}, {"a_mps2", 1.2}}),
                                        run({{"QF7", 0.012}, {"QF2", 6.0}, {"a_mps2", -0.2}})};
  const Evaluation sum =
      combine_conditions(kTwo, {ConditionAggregate::kWeightedSum}, references, runs);
  ASSERT_EQ(sum.status, sim::RunStatus::kOk);
  // q = 0.03/0.04 = 0.75 and 0.012/0.01 = 1.2: (0.5*0.75 + 0.3*1.2) / 0.8 = 0.91875.
  EXPECT_NEAR(sum.values.at("QF7"), 0.91875, 1e-15);
  // q = 0.5 and 1.5: (0.25 + 0.45) / 0.8 = 0.875.
  EXPECT_NEAR(sum.values.at("QF2"), 0.875, 1e-15);
  // Every condition's own values, under its name; criteria are not aggregated.
  EXPECT_EQ(sum.values.at("fast/QF7"), 0.03);
  EXPECT_EQ(sum.values.at("slow/QF7"), 0.012);
  EXPECT_EQ(sum.values.at("slow/a_mps2"), -0.2);
  EXPECT_EQ(sum.values.count("a_mps2"), 0u);
  EXPECT_EQ(sum.coefficients, runs[0].coefficients);

  const Evaluation worst = combine_conditions(kTwo, {ConditionAggregate::kMax}, references, runs);
  EXPECT_NEAR(worst.values.at("QF7"), 1.2, 1e-15);
  EXPECT_NEAR(worst.values.at("QF2"), 1.5, 1e-15);
}

TEST(ConditionAggregate, TheInitialCurveScoresOne) {
  const std::vector<std::map<std::string, double>> references = {{{"QF7", 0.04}}, {{"QF7", 0.01}}};
  const std::vector<Evaluation> runs = {run({{"QF7", 0.04}}), run({{"QF7", 0.01}})};
  for (AggregateRule mode :
       {AggregateRule{ConditionAggregate::kWeightedSum}, AggregateRule{ConditionAggregate::kMax}}) {
    EXPECT_DOUBLE_EQ(combine_conditions(kTwo, mode, references, runs).values.at("QF7"), 1.0);
  }
}

TEST(ConditionAggregate, AQfWithoutAPositiveReferenceIsNotAggregated) {
  const std::vector<std::map<std::string, double>> references = {{{"QF7", 0.04}, {"QF3", 0.0}},
                                                                 {{"QF7", 0.01}, {"QF3", 1.0}}};
  const std::vector<Evaluation> runs = {run({{"QF7", 0.04}, {"QF3", 0.5}}),
                                        run({{"QF7", 0.01}, {"QF3", 0.5}})};
  const Evaluation e =
      combine_conditions(kTwo, {ConditionAggregate::kWeightedSum}, references, runs);
  EXPECT_EQ(e.values.count("QF3"), 0u);
  EXPECT_EQ(e.values.count("QF7"), 1u);
}

TEST(ConditionAggregate, AFailedConditionFailsTheCandidateAndIsNamed) {
  const std::vector<std::map<std::string, double>> references = {{{"QF7", 0.04}}, {{"QF7", 0.01}}};
  Evaluation derailed;
  derailed.coefficients = {0.1, 0.2};
  derailed.status = sim::RunStatus::kDerailed;
  derailed.message = "flange climb";
  const Evaluation e = combine_conditions(kTwo, {ConditionAggregate::kWeightedSum}, references,
                                          {run({{"QF7", 0.03}}), derailed});
  EXPECT_EQ(e.status, sim::RunStatus::kDerailed);
  EXPECT_EQ(e.message, "condition slow: derailed: flange climb");
  EXPECT_EQ(e.values.count("QF7"), 0u);
  // The objective maps it to its failure value, as any failed run.
  const ObjectiveValue v = single_value_objective("QF7", 1e6).evaluate(e);
  EXPECT_TRUE(v.failed);
  EXPECT_EQ(v.value, 1e6);
  EXPECT_THROW(combine_conditions(kTwo, {ConditionAggregate::kMax}, references, {derailed}),
               std::invalid_argument);
}

TEST(ConditionAggregate, ARunStoppedAtItsBoundGivesALowerBoundAndAFailureOutranksIt) {
  const std::vector<std::map<std::string, double>> references = {{{"QF7", 0.04}}, {{"QF7", 0.01}}};
  Evaluation stopped = run({{"QF7", 0.05}});
  stopped.status = sim::RunStatus::kBounded;
  stopped.message = "QF7 above 0.048";
  const Evaluation e = combine_conditions(kTwo, {ConditionAggregate::kWeightedSum}, references,
                                          {stopped, run({{"QF7", 0.012}})});
  EXPECT_EQ(e.status, sim::RunStatus::kBounded);
  EXPECT_EQ(e.message, "condition fast: bounded: QF7 above 0.048");
  // (0.5 * 0.05/0.04 + 0.3 * 1.2) / 0.8 = 1.23125: the full run's aggregate is at least this.
  EXPECT_NEAR(e.values.at("QF7"), 1.23125, 1e-15);
  Evaluation derailed;
  derailed.coefficients = {0.1, 0.2};
  derailed.status = sim::RunStatus::kDerailed;
  derailed.message = "flange climb";
  for (const auto& runs :
       {std::vector<Evaluation>{stopped, derailed}, std::vector<Evaluation>{derailed, stopped}}) {
    const Evaluation f = combine_conditions(kTwo, {ConditionAggregate::kMax}, references, runs);
    EXPECT_EQ(f.status, sim::RunStatus::kDerailed);
    EXPECT_EQ(f.message,
              "condition " +
                  std::string(runs[0].status == sim::RunStatus::kDerailed ? "fast" : "slow") +
                  ": derailed: flange climb");
    EXPECT_EQ(f.values.count("QF7"), 0u);
  }
}

// Condition "slow" scales the quadratic differently and derails where x0 > 1.2.
std::map<std::string, double> fast_values(const std::vector<double>& x) {
  return {{"QF7", 1.0 + std::pow(x[0] - 2.0, 2) + std::pow(x[1] + 0.5, 2)}};
}
std::map<std::string, double> slow_values(const std::vector<double>& x) {
  return {{"QF7", 2.0 + std::pow(x[0] - 1.0, 2) + std::pow(x[1], 2)}};
}

TEST(ConditionsBatchEvaluator, OneJobPerPointAndConditionAndTheInitialCurveOnce) {
  AnalyticBatchEvaluator fast(fast_values), slow(slow_values);
  ConditionsBatchEvaluator evaluator(kTwo, {ConditionAggregate::kWeightedSum}, {&fast, &slow},
                                     {0.0, 0.0});
  const auto out = evaluator.evaluate({{0.0, 0.0}, {1.0, 0.0}, {2.0, -0.5}});
  ASSERT_EQ(out.size(), 3u);
  // The initial curve first (the references), then the batch whole to each condition.
  EXPECT_EQ(fast.batch_sizes, (std::vector<std::size_t>{1, 3}));
  EXPECT_EQ(slow.batch_sizes, (std::vector<std::size_t>{1, 3}));
  // References: fast 1 + 4 + 0.25 = 5.25, slow 2 + 1 = 3.
  EXPECT_DOUBLE_EQ(out[0].values.at("QF7"), 1.0);
  // (1, 0): fast 1 + 1 + 0.25 = 2.25, slow 2: (0.5 * 2.25/5.25 + 0.3 * 2/3) / 0.8.
  EXPECT_NEAR(out[1].values.at("QF7"), (0.5 * 2.25 / 5.25 + 0.3 * 2.0 / 3.0) / 0.8, 1e-15);
  EXPECT_EQ(out[2].values.at("fast/QF7"), 1.0);
  (void)evaluator.evaluate({{0.5, 0.5}});
  EXPECT_EQ(fast.batch_sizes.size(), 3u);  // the references are not evaluated again
}

TEST(ConditionsBatchEvaluator, AnInitialCurveThatFailsInAConditionIsRefusedNamingIt) {
  AnalyticBatchEvaluator fast(fast_values);
  AnalyticBatchEvaluator slow(slow_values, [](const std::vector<double>&) { return true; });
  ConditionsBatchEvaluator evaluator(kTwo, {ConditionAggregate::kWeightedSum}, {&fast, &slow},
                                     {0.0, 0.0});
  try {
    evaluator.evaluate({{1.0, 0.0}});
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("condition slow"), std::string::npos) << e.what();
  }
}

TEST(ConditionsBatchEvaluator, ADerailmentInOneConditionMakesTheCandidateInfeasible) {
  // Alone, the fast condition's optimum is (2, -0.5); there the slow train derails
  // (x0 > 1.2), so the optimum over both stays at x0 <= 1.2.
  AnalyticBatchEvaluator fast(fast_values);
  AnalyticBatchEvaluator slow(slow_values, [](const std::vector<double>& x) { return x[0] > 1.2; });
  ConditionsBatchEvaluator evaluator({{"fast", 1.0}, {"slow", 1e-6}},
                                     {ConditionAggregate::kWeightedSum}, {&fast, &slow},
                                     {0.0, 0.0});
  OptimisationProblem p = box_problem({-1.0, -1.0}, {3.0, 1.0}, {0.0, 0.0});
  p.objectives = {single_value_objective("QF7", 1.0e3)};
  OptimiserSettings s;
  s.algorithm = Algorithm::kPowell;
  s.max_evaluations = 200;
  EvaluationLog log;
  const OptimisationResult r = optimise(p, s, evaluator, log);
  int derailed = 0;
  for (const LogEntry& e : log.entries()) {
    if (e.status != sim::RunStatus::kDerailed) continue;
    ++derailed;
    EXPECT_TRUE(e.failed);
    EXPECT_EQ(e.objectives.front(), 1.0e3);
    EXPECT_EQ(e.message.rfind("condition slow: derailed", 0), 0u) << e.message;
  }
  EXPECT_GT(derailed, 0);
  EXPECT_FALSE(r.best.failed);
  EXPECT_LE(r.best.coefficients[0], 1.2);
  EXPECT_GT(r.best.coefficients[0], 1.0);  // pressed against the derailment boundary
  EXPECT_LT(r.best.objectives.front(), r.initial.objectives.front());
}

TEST(ConditionsBatchEvaluator, EachConditionIsBoundedSoThatItAlonePassesTheAggregateBound) {
  // References at (0, 0): fast 5.25, slow 3; weights 0.5 and 0.3 (sum 0.8).
  for (AggregateRule mode :
       {AggregateRule{ConditionAggregate::kWeightedSum}, AggregateRule{ConditionAggregate::kMax}}) {
    AnalyticBatchEvaluator fast(fast_values), slow(slow_values);
    ConditionsBatchEvaluator evaluator(kTwo, mode, {&fast, &slow}, {0.0, 0.0});
    const ValueBound bound{"QF7", 2.0};
    const auto f = evaluator.condition_bound(bound, 0);
    const auto s = evaluator.condition_bound(bound, 1);
    ASSERT_TRUE(f && s);
    EXPECT_EQ(f->value, "QF7");
    const bool sum = mode.kind == ConditionAggregate::kWeightedSum;
    EXPECT_NEAR(f->above, sum ? 2.0 * 0.8 / 0.5 * 5.25 : 2.0 * 5.25, 1e-12);
    EXPECT_NEAR(s->above, sum ? 2.0 * 0.8 / 0.3 * 3.0 : 2.0 * 3.0, 1e-12);
    // Checked against the aggregate itself: just above a condition's bound, with the other
    // condition at zero, the candidate's aggregate is above the bound; just below, not.
    const std::vector<std::map<std::string, double>> refs = {{{"QF7", 5.25}}, {{"QF7", 3.0}}};
    for (double scale : {1.0 + 1e-9, 1.0 - 1e-9}) {
      const Evaluation e = combine_conditions(
          kTwo, mode, refs, {run({{"QF7", f->above * scale}}), run({{"QF7", 0.0}})});
      EXPECT_EQ(e.values.at("QF7") > bound.above, scale > 1.0);
    }
    // No bound where there is no positive reference to normalise by.
    EXPECT_FALSE(evaluator.condition_bound({"QF3", 2.0}, 0));
  }
}

TEST(ConditionsSection, AggregateIsReadStrictly) {
  nlohmann::json section = {{"objective", "QF7"}, {"aggregate", "max"}};
  JsonReader r(section, "optimisation");
  EXPECT_EQ(parse_optimisation_section(r).aggregate->kind, ConditionAggregate::kMax);
  section["aggregate"] = "mean";
  JsonReader bad(section, "optimisation");
  try {
    parse_optimisation_section(bad);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "optimisation.aggregate");
    EXPECT_NE(std::string(e.what()).find("weighted_sum"), std::string::npos);
  }
}

}  // namespace
}  // namespace tcopt::coordinator::test
