#pragma once
// The bound one condition's run gets from a bound on the aggregate over the conditions
// (docs/optimiser.md, "Bounded evaluations" and "Operating conditions"): a run stopped there
// must prove the aggregate above its bound, whatever the other conditions give.

#include <cstddef>
#include <optional>
#include <vector>

#include "optimise/condition_aggregate.h"

namespace tcopt::coordinator {

/// The factor s such that condition `c`'s normalised value above s * B puts the aggregate
/// above B >= 0 whatever the other conditions' values. Every normalised QF is non-negative
/// and every aggregate non-decreasing in each value, so the others' worst case is 0 and s * B
/// is the largest value condition c can have alone while the aggregate stays at or below B:
///
///   weighted_sum  s = W / w_c                     (W = sum_k w_k)
///   max           s = 1
///   cvar(alpha)   s = max(1, (1 - alpha) W / w_c) (alone, c fills the tail up to its weight)
///   quantile(p)   s = 1 when the others' weight W - w_c is below p W, else nullopt: the
///                 others at 0 then already reach the level, and the quantile is 0 whatever c.
///
/// The quantile's test keeps a relative margin of 1e-9, so that rounding in a sum of weights
/// cannot make it claim a bound the quantile does not honour; s is nullopt also when not finite.
std::optional<double> condition_bound_scale(const std::vector<ConditionWeight>& conditions,
                                            const AggregateRule& rule, std::size_t c);

}  // namespace tcopt::coordinator
