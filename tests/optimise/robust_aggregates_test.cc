// The robust aggregates over operating conditions (quantile, cvar): their values through
// combine_conditions, the per-condition bounds of the bounded evaluations (a property test:
// a condition above its bound always puts the aggregate above the aggregate's), and the
// case syntax with its refusals.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "common/util/input_error.h"
#include "optimise/aggregate_bound.h"
#include "optimise/condition_aggregate.h"
#include "optimise/conditions_batch_evaluator.h"
#include "optimise/optimiser_json.h"
#include "tests/optimise/analytic_batch_evaluator.h"

namespace tcopt::coordinator::test {
namespace {

Evaluation run(double qf7) {
  Evaluation e;
  e.coefficients = {0.1};
  e.values = {{"QF7", qf7}};
  return e;
}

std::vector<ConditionWeight> equal_conditions(std::size_t n) {
  std::vector<ConditionWeight> out;
  for (std::size_t c = 0; c < n; ++c) out.push_back({"s" + std::to_string(c + 1), 1.0});
  return out;
}

TEST(RobustAggregates, CombineConditionsNormalisesThenTakesTheQuantileOrTheCvar) {
  // Four realisations, references 2, 4, 1, 8; runs giving q = 1.5, 0.5, 4, 2.5 (1 .. 4 as
  // the hand-computed set, shuffled): median 1.5 (lower), cvar_0.5 = (4 + 2.5) / 2.
  const auto conditions = equal_conditions(4);
  const std::vector<std::map<std::string, double>> references = {
      {{"QF7", 2.0}}, {{"QF7", 4.0}}, {{"QF7", 1.0}}, {{"QF7", 8.0}}};
  const std::vector<Evaluation> runs = {run(3.0), run(2.0), run(4.0), run(20.0)};
  const auto value = [&](AggregateRule rule) {
    const Evaluation e = combine_conditions(conditions, rule, references, runs);
    EXPECT_EQ(e.status, sim::RunStatus::kOk);
    return e.values.at("QF7");
  };
  EXPECT_EQ(value({ConditionAggregate::kQuantile, 0.5}), 1.5);
  EXPECT_EQ(value({ConditionAggregate::kQuantile, 0.9}), 4.0);
  EXPECT_DOUBLE_EQ(value({ConditionAggregate::kCvar, 0.5}), 3.25);
  EXPECT_DOUBLE_EQ(value({ConditionAggregate::kCvar, 0.75}), 4.0);
  // The initial curve scores 1 under every aggregate.
  const std::vector<Evaluation> initial = {run(2.0), run(4.0), run(1.0), run(8.0)};
  for (const AggregateRule& rule : {AggregateRule{ConditionAggregate::kQuantile, 0.3},
                                    AggregateRule{ConditionAggregate::kCvar, 0.8}}) {
    EXPECT_DOUBLE_EQ(combine_conditions(conditions, rule, references, initial).values.at("QF7"),
                     1.0);
  }
}

TEST(RobustAggregates, BoundScaleOfEachAggregateByHand) {
  // Weights 5, 3, 2 (shares 0.5, 0.3, 0.2).
  const std::vector<ConditionWeight> conditions = {{"a", 5.0}, {"b", 3.0}, {"c", 2.0}};
  const auto scale = [&](AggregateRule rule, std::size_t c) {
    return condition_bound_scale(conditions, rule, c);
  };
  EXPECT_DOUBLE_EQ(*scale({ConditionAggregate::kWeightedSum}, 1), 10.0 / 3.0);
  EXPECT_DOUBLE_EQ(*scale({ConditionAggregate::kMax}, 2), 1.0);
  // cvar_0.6: the tail is 0.4 of the weight. a alone fills it (scale 1); b fills 0.3 of it,
  // so its q must pass 0.4 / 0.3 of the bound; c 0.4 / 0.2 = 2.
  EXPECT_DOUBLE_EQ(*scale({ConditionAggregate::kCvar, 0.6}, 0), 1.0);
  EXPECT_NEAR(*scale({ConditionAggregate::kCvar, 0.6}, 1), 4.0 / 3.0, 1e-14);
  EXPECT_NEAR(*scale({ConditionAggregate::kCvar, 0.6}, 2), 2.0, 1e-14);
  // The quantile at 0.6: only a's share (0.5) is more than 1 - 0.6, so only a can pass it
  // alone; at 0.85 every share is more than 0.15.
  EXPECT_EQ(scale({ConditionAggregate::kQuantile, 0.6}, 0), 1.0);
  EXPECT_FALSE(scale({ConditionAggregate::kQuantile, 0.6}, 1));
  EXPECT_FALSE(scale({ConditionAggregate::kQuantile, 0.6}, 2));
  for (std::size_t c = 0; c < 3; ++c) {
    EXPECT_EQ(scale({ConditionAggregate::kQuantile, 0.85}, c), 1.0) << c;
  }
  // A share exactly 1 - p cannot: the others at 0 reach p, so the quantile is 0. Ten equal
  // realisations at p = 0.9, where the test w_c > (1 - p) W would say it can, since
  // (1 - 0.9) * 10 rounds below 1.
  const auto ten = equal_conditions(10);
  EXPECT_FALSE(condition_bound_scale(ten, {ConditionAggregate::kQuantile, 0.9}, 0));
  std::vector<double> q(10, 0.0);
  q[0] = 1e6;
  EXPECT_EQ(aggregate_values(ten, {ConditionAggregate::kQuantile, 0.9}, q), 0.0);
}

TEST(RobustAggregates, TheQuantilesShareTestKeepsAMarginForTheRoundingOfSums) {
  // The others' weights 0.7, 0.6, 0.7 sum to 1.9999999999999998 in this order and to 2 in the
  // order 0.7, 0.7, 0.6, which is p W at this level: the share test alone would give the
  // fourth condition a bound, yet with the others' values in that order the quantile is the
  // third condition's value, however far the fourth is above its bound.
  const std::vector<ConditionWeight> conditions = {{"a", 0.7}, {"b", 0.6}, {"c", 0.7}, {"d", 0.2}};
  const AggregateRule rule{ConditionAggregate::kQuantile, 0.9090909090909092};
  EXPECT_FALSE(condition_bound_scale(conditions, rule, 3));
  EXPECT_EQ(aggregate_values(conditions, rule, {0.1, 0.3, 0.2, 5.0}), 0.3);
}

TEST(RobustAggregates, AConditionAboveItsBoundAlwaysPutsTheAggregateAboveTheBound) {
  std::mt19937 random(2029);
  std::uniform_int_distribution<int> size(1, 16), kind(0, 3);
  std::uniform_real_distribution<double> unit(0.0, 1.0), weight(0.01, 5.0);
  int proved = 0, unbounded_quantile = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    std::vector<ConditionWeight> conditions;
    const int n = size(random);
    for (int c = 0; c < n; ++c) {
      // Some equal weights, where the quantile's share test sits on its boundary.
      conditions.push_back({"c" + std::to_string(c), trial % 4 == 1 ? 1.0 : weight(random)});
    }
    AggregateRule rule{static_cast<ConditionAggregate>(kind(random)), 0.0};
    if (has_level(rule.kind)) {
      rule.level = trial % 8 == 1 ? std::vector<double>{0.5, 0.75, 0.9}[trial % 3]
                                  : 0.001 + 0.998 * unit(random);
    }
    const double bound = trial % 10 == 0 ? 0.0 : 3.0 * unit(random);
    std::vector<double> q(n);
    for (double& v : q) v = trial % 3 == 0 ? 0.0 : 2.0 * unit(random) * unit(random);
    // One condition pushed just past, or well past, its own bound.
    const std::size_t pushed = random() % static_cast<std::size_t>(n);
    const auto s = condition_bound_scale(conditions, rule, pushed);
    if (s) q[pushed] = *s * bound * (1.0 + (trial % 2 ? 1e-12 : unit(random))) + 1e-300;
    const double aggregate = aggregate_values(conditions, rule, q);
    for (int c = 0; c < n; ++c) {
      const auto sc = condition_bound_scale(conditions, rule, c);
      if (!sc) {
        unbounded_quantile += rule.kind == ConditionAggregate::kQuantile;
        EXPECT_EQ(rule.kind, ConditionAggregate::kQuantile);
        continue;
      }
      if (q[c] > *sc * bound) {
        ++proved;
        EXPECT_GT(aggregate, bound)
            << describe(rule) << ", trial " << trial << ", condition " << c << " of " << n;
      }
    }
    // Just below its bound with every other condition at 0, the aggregate is not above the
    // bound: the bound is the tightest one a condition can have alone.
    if (s && bound > 0.0) {
      std::vector<double> alone(n, 0.0);
      alone[pushed] = *s * bound * (1.0 - 1e-9);
      EXPECT_LE(aggregate_values(conditions, rule, alone), bound)
          << describe(rule) << ", trial " << trial;
    }
  }
  EXPECT_GT(proved, 3000);
  EXPECT_GT(unbounded_quantile, 100);
}

TEST(RobustAggregates, EachConditionsJobGetsItsScaledBound) {
  auto fast = [](const std::vector<double>& x) {
    return std::map<std::string, double>{{"QF7", 2.0 + x[0] * x[0]}};
  };
  auto slow = [](const std::vector<double>& x) {
    return std::map<std::string, double>{{"QF7", 4.0 + x[0] * x[0]}};
  };
  // References 2 and 4 at x = 0; shares 0.75 and 0.25.
  const std::vector<ConditionWeight> conditions = {{"fast", 3.0}, {"slow", 1.0}};
  AnalyticBatchEvaluator f(fast), s(slow);
  ConditionsBatchEvaluator cvar(conditions, {ConditionAggregate::kCvar, 0.5}, {&f, &s}, {0.0});
  const ValueBound bound{"QF7", 1.5};
  EXPECT_NEAR(cvar.condition_bound(bound, 0)->above, 1.5 * 2.0, 1e-14);
  EXPECT_NEAR(cvar.condition_bound(bound, 1)->above, 1.5 * 4.0 * 0.5 / 0.25, 1e-14);
  AnalyticBatchEvaluator f2(fast), s2(slow);
  ConditionsBatchEvaluator median(conditions, {ConditionAggregate::kQuantile, 0.5}, {&f2, &s2},
                                  {0.0});
  EXPECT_NEAR(median.condition_bound(bound, 0)->above, 1.5 * 2.0, 1e-14);
  EXPECT_FALSE(median.condition_bound(bound, 1));
}

nlohmann::json section_with(nlohmann::json aggregate) {
  nlohmann::json section = {{"objective", "QF7"}};
  section.update(aggregate);
  return section;
}

/// The InputError's field, or "" when the section is accepted.
std::string refused_field(const nlohmann::json& section, std::string* message = nullptr) {
  JsonReader r(section, "optimisation");
  try {
    parse_optimisation_section(r);
  } catch (const InputError& e) {
    if (message) *message = e.what();
    return e.field();
  }
  return "";
}

TEST(RobustAggregates, TheLevelIsReadBesideTheAggregate) {
  for (const char* name : {"quantile", "cvar"}) {
    const nlohmann::json section = section_with({{"aggregate", name}, {"aggregate_level", 0.9}});
    JsonReader r(section, "optimisation");
    const auto rule = parse_optimisation_section(r).aggregate;
    ASSERT_TRUE(rule);
    EXPECT_EQ(to_string(rule->kind), name);
    EXPECT_EQ(rule->level, 0.9);
    EXPECT_EQ(describe(*rule), std::string(name) + " at 0.9");
  }
}

TEST(RobustAggregates, BadLevelsAreRefusedNamingTheFieldAndTheRange) {
  std::string message;
  for (double bad : {0.0, 1.0, -0.2, 1.5}) {
    EXPECT_EQ(
        refused_field(section_with({{"aggregate", "cvar"}, {"aggregate_level", bad}}), &message),
        "optimisation.aggregate_level")
        << bad;
    EXPECT_NE(message.find("must be in (0, 1)"), std::string::npos) << message;
  }
  EXPECT_EQ(refused_field(section_with({{"aggregate", "quantile"}}), &message),
            "optimisation.aggregate_level");
  EXPECT_NE(message.find("is required for \"quantile\""), std::string::npos) << message;
  EXPECT_EQ(refused_field(section_with({{"aggregate", "max"}, {"aggregate_level", 0.9}}), &message),
            "optimisation.aggregate_level");
  EXPECT_NE(message.find("not max"), std::string::npos) << message;
  EXPECT_EQ(refused_field(section_with({{"aggregate_level", 0.9}}), &message),
            "optimisation.aggregate_level");
  EXPECT_NE(message.find("not weighted_sum (the default)"), std::string::npos) << message;
  EXPECT_EQ(refused_field(section_with({{"aggregate", "cvar"}, {"aggregate_level", "0.9"}})),
            "optimisation.aggregate_level");
  EXPECT_EQ(refused_field(section_with({{"aggregate", "var"}}), &message),
            "optimisation.aggregate");
  EXPECT_NE(message.find("\"quantile\" or \"cvar\""), std::string::npos) << message;
}

}  // namespace
}  // namespace tcopt::coordinator::test
