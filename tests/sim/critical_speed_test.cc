// The critical-speed search: its decay test on known signals and its bisection on a known
// threshold (the measurement itself is bench/critical_speed_bench.cc).
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "common/sim/critical_speed.h"
#include "common/util/input_error.h"

namespace tcopt::sim {
namespace {

// y(s) = A·exp(σ·s)·sin(2πs/λ), sampled every 0.05 m over 100 m.
std::vector<double> oscillation(double growth_1pm) {
  std::vector<double> y;
  for (int i = 0; i <= 2000; ++i) {
    const double s = 0.05 * i;
    y.push_back(0.003 * std::exp(growth_1pm * s) * std::sin(2.0 * M_PI * s / 12.0));
  }
  return y;
}

TEST(CriticalSpeed, DecayingMotionIsStableSustainedOrGrowingIsNot) {
  const CriticalSpeedOptions options;
  StabilityRun run;
  classify_stability(oscillation(-0.05), options, &run);  // 0.4 % left after 67 m
  EXPECT_TRUE(run.stable);
  EXPECT_NEAR(run.middle_amplitude_m, 0.003 * std::exp(-0.05 * 100.0 / 3.0), 1e-5);
  EXPECT_LT(run.late_amplitude_m, 0.1 * options.offset_m);
  classify_stability(oscillation(-0.01), options, &run);  // 51 % left: not died out
  EXPECT_FALSE(run.stable);
  classify_stability(oscillation(0.0), options, &run);  // a limit cycle
  EXPECT_FALSE(run.stable);
  classify_stability(oscillation(0.01), options, &run);
  EXPECT_FALSE(run.stable);
  // A run that did not reach its end (derailed) is unstable whatever its trace.
  run.status = RunStatus::kDerailed;
  classify_stability(oscillation(-0.05), options, &run);
  EXPECT_FALSE(run.stable);
}

TEST(CriticalSpeed, BisectionBracketsAKnownThreshold) {
  CriticalSpeedOptions options;
  options.tolerance_mps = 0.5;
  const double threshold = 87.3;
  const CriticalSpeedResult r = bisect_critical_speed(
      [&](double v) {
        StabilityRun s;
        s.speed_mps = v;
        s.stable = v < threshold;
        return s;
      },
      options);
  ASSERT_TRUE(r.bracketed);
  EXPECT_LT(r.highest_stable_mps, threshold);
  EXPECT_GE(r.lowest_unstable_mps, threshold);
  EXPECT_LE(r.lowest_unstable_mps - r.highest_stable_mps, options.tolerance_mps);
  EXPECT_NEAR(r.critical_speed_mps, threshold, options.tolerance_mps);
  // Both ends, then log2(105 / 0.5) ≈ 8 bisections.
  EXPECT_EQ(r.runs.size(), 2u + 8u);
}

TEST(CriticalSpeed, AnUnbracketedSearchSaysSo) {
  const CriticalSpeedOptions options;
  const auto always = [](bool stable) {
    return [stable](double v) {
      StabilityRun s;
      s.speed_mps = v;
      s.stable = stable;
      return s;
    };
  };
  EXPECT_FALSE(bisect_critical_speed(always(true), options).bracketed);
  EXPECT_FALSE(bisect_critical_speed(always(false), options).bracketed);
}

TEST(CriticalSpeed, BadOptionsNameTheirField) {
  CriticalSpeedOptions o;
  o.high_mps = 40.0;
  try {
    o.validate();
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "critical_speed.high_mps");
  }
  o = {};
  o.offset_m = 0.0;
  EXPECT_THROW(o.validate(), InputError);
}

}  // namespace
}  // namespace tcopt::sim
