#include "optimise/aggregate_bound.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "optimise/weighted_risk.h"

namespace tcopt::coordinator {

std::optional<double> condition_bound_scale(const std::vector<ConditionWeight>& conditions,
                                            const AggregateRule& rule, std::size_t c) {
  if (c >= conditions.size()) {
    throw std::invalid_argument("condition_bound_scale: condition " + std::to_string(c) + " of " +
                                std::to_string(conditions.size()));
  }
  std::vector<double> weights;
  for (const ConditionWeight& k : conditions) weights.push_back(k.weight);
  const double total = total_weight(weights);
  const double own = weights[c];
  double scale = 1.0;
  switch (rule.kind) {
    case ConditionAggregate::kWeightedSum:
      scale = total / own;
      break;
    case ConditionAggregate::kMax:
      break;
    case ConditionAggregate::kCvar:
      scale = std::max(1.0, (1.0 - rule.level) * total / own);
      break;
    case ConditionAggregate::kQuantile: {
      double others = 0.0;
      for (std::size_t k = 0; k < weights.size(); ++k) {
        if (k != c) others += weights[k];
      }
      constexpr double kMargin = 1e-9;
      if (!(others < rule.level * total * (1.0 - kMargin))) return std::nullopt;
      break;
    }
  }
  if (!std::isfinite(scale)) return std::nullopt;
  return scale;
}

}  // namespace tcopt::coordinator
