// Bounded evaluations (RunInputs::stop_above): a run stops once a QF's integral so far, over
// the window's whole length, passes the bound. Every integrand is non-negative, so what a
// stopped run reports must be a lower bound of the full run's QFs, and a bound the full run
// never passes must leave the run as it was, bit for bit.
#include <limits>

#include <gtest/gtest.h>

#include "common/case/case.h"
#include "common/sim/evaluate.h"
#include "common/util/input_error.h"
#include "common/util/json_reader.h"
#include "tests/support/run_command.h"

namespace tcopt::sim {
namespace {

// The end of the straight and the start of the transition (the seed route's windowed case):
// a short run whose QF7 accumulates over its whole length.
cases::Case windowed_seed_route() {
  nlohmann::json j = read_json_file(test_support::source_path("cases/paper-route.json"));
  j["simulation"] = {{"start_m", 40.0}, {"end_m", 80.0}};
  return cases::parse_case(j);
}

constexpr int kQf7 = 6;

TEST(BoundedRun, StopsWithLowerBoundsOfTheFullRunsQualityFunctions) {
  const cases::Case c = windowed_seed_route();
  const Evaluation full = evaluate(c, {});
  ASSERT_EQ(full.run.status, RunStatus::kOk) << full.run.message;
  for (const double fraction : {0.2, 0.5, 0.9}) {
    const double above = fraction * full.run.qf[kQf7];
    const Evaluation bounded = evaluate(c, {}, {}, QfBound{kQf7, above});
    ASSERT_EQ(bounded.run.status, RunStatus::kBounded) << fraction;
    EXPECT_GT(bounded.run.qf[kQf7], above) << "stopped before the bound was passed";
    EXPECT_LT(bounded.run.reached_m, 80.0) << fraction;
    EXPECT_LT(bounded.run.samples, full.run.samples) << fraction;
    EXPECT_NE(bounded.run.message.find("QF7"), std::string::npos) << bounded.run.message;
    for (int q = 0; q < kQualityFunctionCount; ++q) {
      const auto i = static_cast<std::size_t>(q);
      EXPECT_GE(bounded.run.qf[i], 0.0) << "QF" << q + 1;
      EXPECT_LE(bounded.run.qf[i], full.run.qf[i]) << "QF" << q + 1 << " at " << fraction;
    }
  }
}

TEST(BoundedRun, StopIsDeterministic) {
  const cases::Case c = windowed_seed_route();
  const Evaluation full = evaluate(c, {});
  const QfBound bound{kQf7, 0.5 * full.run.qf[kQf7]};
  const Evaluation a = evaluate(c, {}, {}, bound);
  const Evaluation b = evaluate(c, {}, {}, bound);
  ASSERT_EQ(a.run.status, RunStatus::kBounded);
  EXPECT_EQ(a.run.reached_m, b.run.reached_m);
  EXPECT_EQ(a.run.samples, b.run.samples);
  EXPECT_EQ(a.run.statistics.steps, b.run.statistics.steps);
  for (std::size_t q = 0; q < a.run.qf.size(); ++q) EXPECT_EQ(a.run.qf[q], b.run.qf[q]) << q;
}

TEST(BoundedRun, BoundNeverPassedLeavesTheRunBitForBit) {
  const cases::Case c = windowed_seed_route();
  const Evaluation full = evaluate(c, {});
  // The full run's own QF7 is not passed either: the stop needs the bound exceeded.
  for (const double above : {full.run.qf[kQf7], 2.0 * full.run.qf[kQf7]}) {
    const Evaluation bounded = evaluate(c, {}, {}, QfBound{kQf7, above});
    ASSERT_EQ(bounded.run.status, RunStatus::kOk) << bounded.run.message;
    for (std::size_t q = 0; q < full.run.qf.size(); ++q) {
      EXPECT_EQ(bounded.run.qf[q], full.run.qf[q]) << q;
    }
    EXPECT_EQ(bounded.run.statistics.steps, full.run.statistics.steps);
  }
}

TEST(BoundedRun, RefusesABoundThatNamesNoQualityFunctionOrIsNotFinite) {
  const cases::Case c = windowed_seed_route();
  EXPECT_THROW(evaluate(c, {}, {}, QfBound{9, 1.0}), InputError);
  EXPECT_THROW(evaluate(c, {}, {}, QfBound{-1, 1.0}), InputError);
  EXPECT_THROW(evaluate(c, {}, {}, QfBound{kQf7, std::numeric_limits<double>::quiet_NaN()}),
               InputError);
  EXPECT_THROW(evaluate(c, {}, {}, QfBound{kQf7, std::numeric_limits<double>::infinity()}),
               InputError);
}

}  // namespace
}  // namespace tcopt::sim
