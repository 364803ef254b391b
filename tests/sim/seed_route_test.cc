// The seed's route (Sec. 4) with the Eq. (11) curve: runs to the end with finite,
// reproducible QFs, and a curve with a curvature kink excites more.
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "common/case/case.h"
#include "common/sim/evaluate.h"
#include "common/util/input_error.h"
#include "common/util/json_reader.h"
#include "tests/support/run_command.h"

namespace tcopt::sim {
namespace {

nlohmann::json paper_route() {
  return read_json_file(test_support::source_path("cases/paper-route.json"));
}

TEST(SeedRoute, RunsToTheEndWithFiniteQualityFunctions) {
  const cases::Case c = cases::parse_case(paper_route());
  const Evaluation e = evaluate(c, {});
  ASSERT_EQ(e.run.status, RunStatus::kOk) << e.run.message;
  EXPECT_NEAR(e.run.reached_m, 252.5, 1e-9);
  for (double q : e.run.qf) {
    EXPECT_TRUE(std::isfinite(q));
    EXPECT_GT(q, 0.0);
  }
  // QF6 is the mean sum of wheel loads: the weight, raised in the canted circle by the
  // centripetal component (W·(cos φ + (v²/gR) sin φ) ≈ 1.06 W there).
  const double weight = (c.vehicle.bodies[0].mass_kg + 2.0 * c.vehicle.bodies[1].mass_kg) * 9.80665;
  EXPECT_GT(e.run.qf[5], weight);
  EXPECT_LT(e.run.qf[5], 1.06 * weight);
  // The circle's unbalanced acceleration (2.31 m/s²) is felt by the car body.
  EXPECT_GT(e.run.max_body_specific_force_mps2, 2.0);
  EXPECT_GT(e.run.statistics.steps, 0);
  EXPECT_GT(e.run.statistics.rhs_evaluations, e.run.statistics.steps);
}

nlohmann::json windowed(const std::string& family) {
  nlohmann::json j = paper_route();
  // The run covers the end of the straight and the first part of the transition, where a
  // clothoid's curvature has its kink (l = 50 m).
  j["simulation"] = {{"start_m", 40.0}, {"end_m", 80.0}};
  if (!family.empty()) {
    j["route"]["sections"][1]["transition"]["shape"] = {{"family", family}};
  }
  return j;
}

TEST(SeedRoute, QualityFunctionsAreReproducibleBitForBit) {
  const cases::Case c = cases::parse_case(windowed(""));
  const Evaluation a = evaluate(c, {});
  const Evaluation b = evaluate(c, {});
  ASSERT_EQ(a.run.status, RunStatus::kOk) << a.run.message;
  for (std::size_t q = 0; q < a.run.qf.size(); ++q) EXPECT_EQ(a.run.qf[q], b.run.qf[q]) << q;
  EXPECT_EQ(a.run.statistics.steps, b.run.statistics.steps);
}

TEST(SeedRoute, AHistoryChangesNoValueAndEveryRowIsASample) {
  // The samples skip grid points inside long integrator steps (next_sample); the choice must
  // not depend on whether a history is written, and every history row must be a sample.
  const cases::Case c = cases::parse_case(paper_route());
  const Evaluation quiet = evaluate(c, {});
  std::vector<double> rows_m;
  const Evaluation recorded =
      evaluate(c, {}, [&](const RunSample& sample) { rows_m.push_back(sample.s_m); });
  ASSERT_EQ(quiet.run.status, RunStatus::kOk) << quiet.run.message;
  for (std::size_t q = 0; q < quiet.run.qf.size(); ++q) {
    EXPECT_EQ(quiet.run.qf[q], recorded.run.qf[q]) << q;
  }
  EXPECT_EQ(quiet.run.samples, recorded.run.samples);
  // 252.5 m at 0.5 m: rows at 0, 0.5, ..., 252.5 m.
  ASSERT_EQ(rows_m.size(), 506u);
  for (std::size_t i = 0; i < rows_m.size(); ++i) EXPECT_NEAR(rows_m[i], 0.5 * i, 1e-9) << i;
  // Fewer samples than the 0.05 m grid has points (5 051), but more than the rows: the
  // flange-contact stretch of the transition is sampled on every grid point.
  EXPECT_LT(quiet.run.samples, 5051);
  EXPECT_GT(quiet.run.samples, 2 * 506);
}

TEST(SeedRoute, TheSampleGridChangesNoQualityFunction) {
  // The QFs are integrated over the integrator's steps, which do not depend on the samples:
  // a grid 5 times finer (and one row per sample) gives them bit for bit, with more samples.
  const cases::Case coarse = cases::parse_case(windowed(""));
  nlohmann::json j = windowed("");
  j["simulation"]["sample_step_m"] = 0.01;
  j["simulation"]["output_step_m"] = 0.01;
  const cases::Case fine = cases::parse_case(j);
  const Evaluation a = evaluate(coarse, {});
  const Evaluation b = evaluate(fine, {});
  ASSERT_EQ(a.run.status, RunStatus::kOk) << a.run.message;
  ASSERT_EQ(b.run.status, RunStatus::kOk) << b.run.message;
  for (std::size_t q = 0; q < a.run.qf.size(); ++q) EXPECT_EQ(a.run.qf[q], b.run.qf[q]) << q;
  EXPECT_EQ(a.run.statistics.steps, b.run.statistics.steps);
  EXPECT_GT(b.run.samples, 4 * a.run.samples);
}

TEST(SampleGrid, TheNextSampleIsAsFarAsTheStepReachesOnADivisorOfTheRowSpacing) {
  // Steps shorter than the grid, or not a number: the next grid point.
  EXPECT_EQ(next_sample(7, 0.3, 10), 8);
  EXPECT_EQ(next_sample(7, std::nan(""), 10), 8);
  EXPECT_EQ(next_sample(7, -1.0, 10), 8);
  // 3.7 grid steps: 3 is no divisor of 10, so 2, the next multiple of 2 after 7.
  EXPECT_EQ(next_sample(7, 3.7, 10), 8);
  EXPECT_EQ(next_sample(8, 3.7, 10), 10);
  EXPECT_EQ(next_sample(10, 5.0, 10), 15);
  // Longer than a row spacing: the next row.
  EXPECT_EQ(next_sample(12, 1e9, 10), 20);
  EXPECT_EQ(next_sample(12, std::numeric_limits<double>::infinity(), 10), 20);
  // One grid step between rows (critical-speed runs): every grid point.
  EXPECT_EQ(next_sample(12, 50.0, 1), 13);
  // Whatever the steps, no row is skipped.
  for (double step : {0.5, 1.0, 2.5, 3.0, 4.9, 6.0, 7.5, 9.99, 11.0}) {
    for (long long k = 0; k < 40; ++k) {
      const long long next = next_sample(k, step, 10);
      EXPECT_GT(next, k);
      EXPECT_LE(next, (k / 10 + 1) * 10) << k << " " << step;
    }
  }
}

TEST(SeedRoute, ACurvatureKinkExcitesTheWheelsetsMoreThanEq11) {
  const Evaluation smooth = evaluate(cases::parse_case(windowed("")), {});
  const Evaluation kinked = evaluate(cases::parse_case(windowed("clothoid")), {});
  ASSERT_EQ(smooth.run.status, RunStatus::kOk) << smooth.run.message;
  ASSERT_EQ(kinked.run.status, RunStatus::kOk) << kinked.run.message;
  // QF8: wheelset lateral accelerations; QF9: car body.
  EXPECT_GT(kinked.run.qf[7], smooth.run.qf[7]);
  EXPECT_GT(kinked.run.qf[8], smooth.run.qf[8]);
}

TEST(SeedRoute, CoefficientsOfTheWrongCountAreRejected) {
  const cases::Case c = cases::parse_case(paper_route());
  const std::vector<double> three = {1.0, 2.0, 3.0};
  EXPECT_THROW(route_with_coefficients(c, three), InputError);
  const std::vector<double> four = {-0.26498, 1.3646, -2.736, 2.0801};  // seed Fig. 5
  EXPECT_NO_THROW(route_with_coefficients(c, four));
}

}  // namespace
}  // namespace tcopt::sim
