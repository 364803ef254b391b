#include "optimise/weighted_risk.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace tcopt::coordinator {
namespace {

void check(const std::vector<double>& values, const std::vector<double>& weights,
           const char* what) {
  if (values.empty() || values.size() != weights.size()) {
    throw std::invalid_argument(std::string(what) + ": " + std::to_string(values.size()) +
                                " values and " + std::to_string(weights.size()) + " weights");
  }
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (!std::isfinite(values[k]) || !std::isfinite(weights[k]) || !(weights[k] > 0.0)) {
      throw std::invalid_argument(std::string(what) + ": value " + std::to_string(values[k]) +
                                  " with weight " + std::to_string(weights[k]));
    }
  }
}

/// Indices by increasing value; ties keep the index order, so the result never depends on
/// the sort's implementation.
std::vector<std::size_t> ascending(const std::vector<double>& values) {
  std::vector<std::size_t> order(values.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
  return order;
}

}  // namespace

double total_weight(const std::vector<double>& weights) {
  double sum = 0.0;
  for (double w : weights) sum += w;
  return sum;
}

double weighted_lower_quantile(const std::vector<double>& values,
                               const std::vector<double>& weights, double p) {
  check(values, weights, "weighted_lower_quantile");
  if (!(p > 0.0 && p <= 1.0)) {
    throw std::invalid_argument("weighted_lower_quantile: p = " + std::to_string(p) +
                                " is not in (0, 1]");
  }
  const double needed = p * total_weight(weights);
  const std::vector<std::size_t> order = ascending(values);
  double cumulative = 0.0;
  for (std::size_t k : order) {
    cumulative += weights[k];
    if (cumulative >= needed) return values[k];
  }
  // Only rounding of the sum can leave p = 1 short of the total: the maximum is the answer.
  return values[order.back()];
}

double weighted_cvar(const std::vector<double>& values, const std::vector<double>& weights,
                     double alpha) {
  check(values, weights, "weighted_cvar");
  if (!(alpha >= 0.0 && alpha < 1.0)) {
    throw std::invalid_argument("weighted_cvar: alpha = " + std::to_string(alpha) +
                                " is not in [0, 1)");
  }
  const double tail = (1.0 - alpha) * total_weight(weights);
  std::vector<std::size_t> order = ascending(values);
  std::reverse(order.begin(), order.end());
  // The worst values first, each with as much of its weight as the tail still needs: the one
  // at the quantile contributes the fraction that makes the measure continuous in the weights.
  double taken = 0.0;
  double sum = 0.0;
  for (std::size_t k : order) {
    const double share = std::min(weights[k], tail - taken);
    if (!(share > 0.0)) break;
    sum += share * values[k];
    taken += share;
  }
  // A weighted mean of the values taken, over the weight actually taken (the tail up to
  // rounding). The division can still round an ulp past the largest value: clamped, so that
  // near alpha = 1 the measure is the maximum exactly, as max is.
  return std::min(sum / taken, values[order.front()]);
}

}  // namespace tcopt::coordinator
