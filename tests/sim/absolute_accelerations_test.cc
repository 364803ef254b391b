// QF7-QF9 with absolute lateral accelerations (summary.json "qf_absolute"): the relative QFs
// plus the track frames' own acceleration v² k cos Φ. Checked against the circle's closed form
// and against the relative QFs where the frames do not accelerate.
#include <cmath>

#include <gtest/gtest.h>

#include "common/case/case.h"
#include "common/sim/evaluate.h"
#include "common/util/json_reader.h"
#include "tests/support/run_command.h"

namespace tcopt::sim {
namespace {

constexpr std::size_t kQf7 = 6, kQf8 = 7, kQf9 = 8;

Evaluation seed_route_window(double begin_m, double end_m) {
  nlohmann::json j = read_json_file(test_support::source_path("cases/paper-route.json"));
  j["simulation"] = {{"qf_window_begin_m", begin_m}, {"qf_window_end_m", end_m}};
  const Evaluation e = evaluate(cases::parse_case(j), {});
  EXPECT_EQ(e.run.status, RunStatus::kOk) << e.run.message;
  return e;
}

TEST(AbsoluteAccelerations, InTheCircleTheyAreTheCentripetalAccelerationWithinTheRelativeOnes) {
  // The seed route's circle from 152.5 m (R = 600 m, H = 0.16 m on 2b = 1.5 m, v = 45 m/s);
  // the window starts once the wheelsets (±4.5 m) are in it. |ÿ + a| and a differ by at most
  // |ÿ| (triangle inequality), so each absolute QF lies within its relative one of the closed
  // form, per body.
  const Evaluation e = seed_route_window(160.0, 250.0);
  const double v = 45.0, radius = 600.0, cant_angle = std::asin(0.16 / 1.5);
  const double centripetal = v * v / radius * std::cos(cant_angle);
  const auto& abs = e.run.qf_absolute;
  const auto& rel = e.run.qf;
  EXPECT_NEAR(abs[2], centripetal, rel[kQf9] + 1e-9) << "car body";
  EXPECT_NEAR(abs[1], 2.0 * centripetal, rel[kQf8] + 1e-9) << "two wheelsets";
  EXPECT_NEAR(abs[0], 3.0 * centripetal, rel[kQf7] + 1e-9) << "all three";
  EXPECT_NEAR(abs[0], abs[1] + abs[2], 1e-12 * abs[0]);
}

TEST(AbsoluteAccelerations, OnTheStraightTheyAreTheRelativeOnes) {
  // The transition starts at 50 m; the leading wheelset is 4.5 m ahead of the car body.
  const Evaluation e = seed_route_window(5.0, 40.0);
  for (std::size_t q = 0; q < 3; ++q) {
    EXPECT_NEAR(e.run.qf_absolute[q], e.run.qf[kQf7 + q], 1e-9 * e.run.qf[kQf7 + q] + 1e-15)
        << "QF" << 7 + q;
  }
}

TEST(AbsoluteAccelerations, AreReportedOnlyForARunThatReachedItsEnd) {
  nlohmann::json j = read_json_file(test_support::source_path("cases/paper-route.json"));
  j["simulation"] = {{"start_m", 40.0}, {"end_m", 80.0}};
  const cases::Case c = cases::parse_case(j);
  const Evaluation full = evaluate(c, {});
  const Evaluation bounded =
      evaluate(c, {}, {}, QfBound{static_cast<int>(kQf7), 0.5 * full.run.qf[kQf7]});
  ASSERT_EQ(bounded.run.status, RunStatus::kBounded);
  for (double v : bounded.run.qf_absolute) EXPECT_TRUE(std::isnan(v));
  for (double v : full.run.qf_absolute) EXPECT_TRUE(std::isfinite(v));
}

}  // namespace
}  // namespace tcopt::sim
