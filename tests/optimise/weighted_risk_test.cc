// The weighted lower quantile and the conditional value at risk (optimise/weighted_risk.h)
// against hand-computed sets, the Rockafellar-Uryasev minimisation formula, their limits, and
// the properties the bounded evaluations rely on.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "optimise/weighted_risk.h"

namespace tcopt::coordinator::test {
namespace {

const std::vector<double> kOneToFour = {3.0, 1.0, 4.0, 2.0};  // order does not matter
const std::vector<double> kEqual = {1.0, 1.0, 1.0, 1.0};

TEST(WeightedRisk, EqualWeightsMatchHandComputedValues) {
  // Cumulative shares 0.25, 0.5, 0.75, 1 at 1, 2, 3, 4: the lower quantile is the first value
  // whose share reaches p.
  EXPECT_EQ(weighted_lower_quantile(kOneToFour, kEqual, 0.25), 1.0);
  EXPECT_EQ(weighted_lower_quantile(kOneToFour, kEqual, 0.26), 2.0);
  EXPECT_EQ(weighted_lower_quantile(kOneToFour, kEqual, 0.5), 2.0);
  EXPECT_EQ(weighted_lower_quantile(kOneToFour, kEqual, 0.75), 3.0);
  EXPECT_EQ(weighted_lower_quantile(kOneToFour, kEqual, 0.9), 4.0);
  EXPECT_EQ(weighted_lower_quantile(kOneToFour, kEqual, 1.0), 4.0);
  // The worst half {3, 4}, the worst quarter {4}, the worst three quarters {2, 3, 4}.
  EXPECT_DOUBLE_EQ(weighted_cvar(kOneToFour, kEqual, 0.5), 3.5);
  EXPECT_DOUBLE_EQ(weighted_cvar(kOneToFour, kEqual, 0.75), 4.0);
  EXPECT_DOUBLE_EQ(weighted_cvar(kOneToFour, kEqual, 0.25), 3.0);
  // Between atoms the tail takes a fraction of one: alpha 0.6 leaves 0.4 = 0.25 of 4 and
  // 0.15 of 3, (1 + 0.45) / 0.4 = 3.625.
  EXPECT_NEAR(weighted_cvar(kOneToFour, kEqual, 0.6), 3.625, 1e-14);
}

TEST(WeightedRisk, UnequalWeightsTakeAFractionOfTheAtomAtTheQuantile) {
  // Shares 0.5, 0.3, 0.2 at 1, 2, 3 (weights 5, 3, 2; cumulative 0.5, 0.8, 1).
  const std::vector<double> values = {3.0, 1.0, 2.0};
  const std::vector<double> weights = {2.0, 5.0, 3.0};
  EXPECT_EQ(weighted_lower_quantile(values, weights, 0.5), 1.0);
  EXPECT_EQ(weighted_lower_quantile(values, weights, 0.7), 2.0);
  EXPECT_EQ(weighted_lower_quantile(values, weights, 0.81), 3.0);
  // alpha 0.7: the tail 0.3 is all of 3 (0.2) and 0.1 of the atom at 2, the quantile:
  // (0.2 * 3 + 0.1 * 2) / 0.3 = 8/3. Rockafellar-Uryasev: VaR 2, 2 + 0.2 * (3 - 2) / 0.3.
  EXPECT_NEAR(weighted_cvar(values, weights, 0.7), 8.0 / 3.0, 1e-14);
  // alpha 0.5: the tail is 3 and 2 whole, (0.6 + 0.6) / 0.5 = 2.4; no fraction needed.
  EXPECT_NEAR(weighted_cvar(values, weights, 0.5), 2.4, 1e-14);
}

TEST(WeightedRisk, CvarEqualsTheRockafellarUryasevMinimumAtTheQuantile) {
  // CVaR_alpha = min_z z + E[(v - z)^+] / (1 - alpha), the minimum at z = VaR_alpha, the lower
  // alpha-quantile (Rockafellar and Uryasev 2002, Theorem 10). The function is piecewise
  // linear with kinks at the values, so its minimum over the values is its minimum.
  std::mt19937 random(29);
  std::uniform_int_distribution<int> size(1, 9);
  std::uniform_real_distribution<double> value(0.0, 5.0), weight(0.05, 3.0), level(0.0, 0.999);
  for (int trial = 0; trial < 500; ++trial) {
    std::vector<double> v(size(random)), w(v.size());
    for (std::size_t k = 0; k < v.size(); ++k) {
      v[k] = value(random);
      w[k] = weight(random);
    }
    if (trial % 3 == 0) v.back() = v.front();  // ties
    const double alpha = level(random);
    double total = 0.0;
    for (double x : w) total += x;
    auto ru = [&](double z) {
      double excess = 0.0;
      for (std::size_t k = 0; k < v.size(); ++k) excess += w[k] / total * std::max(0.0, v[k] - z);
      return z + excess / (1.0 - alpha);
    };
    double minimum = std::numeric_limits<double>::infinity();
    for (double z : v) minimum = std::min(minimum, ru(z));
    const double cvar = weighted_cvar(v, w, alpha);
    EXPECT_NEAR(cvar, minimum, 1e-9 * (1.0 + minimum)) << "trial " << trial;
    if (alpha > 0.0) {
      EXPECT_NEAR(ru(weighted_lower_quantile(v, w, alpha)), minimum, 1e-9 * (1.0 + minimum))
          << "trial " << trial;
    }
    EXPECT_GE(cvar, weighted_lower_quantile(v, w, std::max(alpha, 1e-12)) - 1e-12);
    EXPECT_LE(cvar, *std::max_element(v.begin(), v.end()));
  }
}

TEST(WeightedRisk, CvarGoesFromTheWeightedMeanToTheMaximum) {
  const std::vector<double> values = {0.7, 1.9, 1.1, 0.4};
  const std::vector<double> weights = {0.5, 0.1, 0.3, 0.1};
  const double mean = (0.5 * 0.7 + 0.1 * 1.9 + 0.3 * 1.1 + 0.1 * 0.4) / 1.0;
  EXPECT_NEAR(weighted_cvar(values, weights, 0.0), mean, 1e-15);
  EXPECT_NEAR(weighted_cvar(values, weights, 1e-12), mean, 1e-11);
  // Once the tail is within the worst value's weight (1 - alpha <= 0.1), it is that value.
  EXPECT_DOUBLE_EQ(weighted_cvar(values, weights, 0.9), 1.9);
  EXPECT_DOUBLE_EQ(weighted_cvar(values, weights, 1.0 - 1e-12), 1.9);
  // Non-decreasing in the level in between.
  double previous = mean;
  for (double alpha = 0.05; alpha < 1.0; alpha += 0.05) {
    const double c = weighted_cvar(values, weights, alpha);
    EXPECT_GE(c, previous - 1e-15) << alpha;
    previous = c;
  }
}

TEST(WeightedRisk, CvarIsContinuousInTheWeightsWhereTheQuantileJumps) {
  // At alpha 0.5 the worst value 4 has share w / (w + 3): crossing 0.5 at w = 3 moves the
  // quantile from 2 to 4 at once, the cvar only by the change of the fraction.
  const std::vector<double> values = {1.0, 2.0, 4.0};
  for (double eps : {1e-6, 1e-9}) {
    const std::vector<double> below = {1.0, 2.0, 3.0 - eps};
    const std::vector<double> above = {1.0, 2.0, 3.0 + eps};
    EXPECT_EQ(weighted_lower_quantile(values, below, 0.5), 2.0);
    EXPECT_EQ(weighted_lower_quantile(values, above, 0.5), 4.0);
    EXPECT_NEAR(weighted_cvar(values, below, 0.5), weighted_cvar(values, above, 0.5), 10 * eps);
  }
  EXPECT_DOUBLE_EQ(weighted_cvar(values, {1.0, 2.0, 3.0}, 0.5), 4.0);
}

TEST(WeightedRisk, BothAreNonDecreasingInEveryValue) {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> value(0.0, 3.0), weight(0.1, 2.0), level(0.01, 0.99),
      raise(0.0, 1.0);
  for (int trial = 0; trial < 500; ++trial) {
    std::vector<double> v(1 + trial % 7), w(v.size());
    for (std::size_t k = 0; k < v.size(); ++k) {
      v[k] = value(random);
      w[k] = weight(random);
    }
    const double p = level(random);
    std::vector<double> higher = v;
    higher[trial % v.size()] += trial % 5 == 0 ? 0.0 : raise(random);
    EXPECT_GE(weighted_lower_quantile(higher, w, p), weighted_lower_quantile(v, w, p));
    EXPECT_GE(weighted_cvar(higher, w, p), weighted_cvar(v, w, p));
  }
}

TEST(WeightedRisk, BadInputIsRefused) {
  EXPECT_THROW(weighted_cvar({}, {}, 0.5), std::invalid_argument);
  EXPECT_THROW(weighted_cvar({1.0}, {1.0, 2.0}, 0.5), std::invalid_argument);
  EXPECT_THROW(weighted_cvar({1.0}, {0.0}, 0.5), std::invalid_argument);
  EXPECT_THROW(weighted_cvar({std::nan("")}, {1.0}, 0.5), std::invalid_argument);
  EXPECT_THROW(weighted_cvar({1.0}, {1.0}, 1.0), std::invalid_argument);
  EXPECT_THROW(weighted_cvar({1.0}, {1.0}, -0.1), std::invalid_argument);
  EXPECT_THROW(weighted_lower_quantile({1.0}, {1.0}, 0.0), std::invalid_argument);
  EXPECT_THROW(weighted_lower_quantile({1.0}, {1.0}, 1.1), std::invalid_argument);
}

}  // namespace
}  // namespace tcopt::coordinator::test
