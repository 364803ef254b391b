// A condition study's cases and cross table, against hand-computed values.
#include "report/condition_study.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/case/case.h"
#include "common/case/case_file.h"
#include "tests/support/run_command.h"

namespace tcopt::coordinator::report {
namespace {

ConditionStudyPlan short_mix() {
  ConditionStudyPlan p;
  p.section = "traffic_mix";
  p.file = test_support::source_path("tests/data/short-route-conditions.json");
  p.name = "mix";
  p.content = cases::read_self_contained_case(p.file.string());
  return p;
}

TEST(ConditionStudy, TheMixAndEachConditionAloneWithItsOwnConstraints) {
  const auto runs = condition_study_cases(short_mix(), 3);
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(runs[0].label, "the traffic mix");
  EXPECT_EQ(runs[0].content["optimisation"]["optimiser"]["max_evaluations"], 3);
  EXPECT_EQ(runs[1].name, "mix-only-fast");
  EXPECT_EQ(runs[2].label, "empty");
  // Each alone is a case of one condition: its speed, no conditions, no aggregate.
  const cases::Case empty = cases::parse_case(runs[2].content);
  EXPECT_TRUE(empty.conditions.empty());
  EXPECT_EQ(empty.speed, 25.0);
  EXPECT_EQ(empty.vehicle.bodies[0].mass_kg, 10000.0);
  EXPECT_FALSE(runs[2].content["optimisation"].contains("aggregate"));
  // The mix's limit on empty/a_mps2 becomes a_mps2 for the empty train, none for the fast.
  EXPECT_EQ(runs[2].content["optimisation"]["constraints"][0]["value"], "a_mps2");
  EXPECT_FALSE(runs[1].content["optimisation"].contains("constraints"));
  EXPECT_EQ(runs[1].content["optimisation"]["optimiser"]["max_evaluations"], 3);
}

TEST(ConditionStudy, CrossTableNormalisesByTheInitialRowAndAggregates) {
  CrossTable t;
  t.value_name = "QF7";
  t.conditions = {{"fast", "", 45.0, 0.5, {}}, {"slow", "", 20.0, 0.25, {}}};
  t.rows = {{"initial curve", {}, {"ok", "ok"}, {0.04, 0.01}},
            {"optimum for fast", {}, {"ok", "ok"}, {0.03, 0.012}},
            {"derails", {}, {"ok", "derailed"}, {0.03, NAN}}};
  EXPECT_DOUBLE_EQ(t.normalised(1, 0), 0.75);
  EXPECT_DOUBLE_EQ(t.normalised(1, 1), 1.2);
  EXPECT_DOUBLE_EQ(t.aggregated(0), 1.0);
  // (0.5 * 0.75 + 0.25 * 1.2) / 0.75 = 0.9.
  EXPECT_NEAR(t.aggregated(1), 0.9, 1e-15);
  t.aggregate = {ConditionAggregate::kMax};
  EXPECT_DOUBLE_EQ(t.aggregated(1), 1.2);
  EXPECT_TRUE(std::isnan(t.aggregated(2)));
  EXPECT_TRUE(std::isnan(t.normalised(2, 1)));
  const std::string md = condition_study_markdown(t, "mix", "figures/x.png");
  EXPECT_NE(md.find("| derails | 0.03 | derailed |"), std::string::npos) << md;
  EXPECT_NE(md.find("| optimum for fast | 0.03 | 0.012 | 0.75 | 1.2 | 1.2 |"), std::string::npos)
      << md;
}

}  // namespace
}  // namespace tcopt::coordinator::report
