#pragma once
// Risk measures of a finite weighted set of values (docs/optimiser.md, "Operating
// conditions"): the distribution puts mass w_k / sum_j w_j on value v_k. Both are
// non-decreasing in every value, which is what lets a run stopped at its bound (a lower
// bound of its value) give a lower bound of the measure.

#include <vector>

namespace tcopt::coordinator {

/// The lower p-quantile: the smallest v_k whose cumulative weight, sum of w_j over v_j <= v_k,
/// reaches p * sum_j w_j (the left-continuous inverse of the distribution function, which is
/// the value at risk of Rockafellar and Uryasev). `p` in (0, 1]; p = 1 gives the maximum.
/// Throws std::invalid_argument for empty or mismatched inputs, a weight not finite and
/// positive, a value not finite, or p outside (0, 1].
double weighted_lower_quantile(const std::vector<double>& values,
                               const std::vector<double>& weights, double p);

/// The conditional value at risk at level alpha (Rockafellar and Uryasev 2002, "Conditional
/// value-at-risk for general loss distributions", J. Banking & Finance 26, 1443-1471): the
/// weighted mean of the worst (1 - alpha) share of the weight, the value at the lower
/// alpha-quantile counting only with the part of its weight that the share needs. Equal to
/// min_z z + E[(v - z)^+] / (1 - alpha); continuous in the weights; the weighted mean at
/// alpha = 0 and the maximum as alpha -> 1. `alpha` in [0, 1). Throws std::invalid_argument
/// as weighted_lower_quantile, or for alpha outside [0, 1).
double weighted_cvar(const std::vector<double>& values, const std::vector<double>& weights,
                     double alpha);

/// sum_k w_k in index order, the total both measures compare their cumulative weights with
/// (so that a caller's own comparison, e.g. a bound's, rounds the same way).
double total_weight(const std::vector<double>& weights);

}  // namespace tcopt::coordinator
