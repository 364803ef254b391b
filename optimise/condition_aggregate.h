#pragma once
// One candidate scored over the operating conditions of a case (docs/optimiser.md,
// "Operating conditions"): each condition's run, its values named "<condition>/<value>",
// and each QF aggregated over the conditions after normalising it by that condition's value
// for the initial curve, so that a freight train's QF and a passenger train's can be added.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "optimise/batch_evaluator.h"

namespace tcopt::coordinator {

/// How the normalised QFs of the conditions make one value.
enum class ConditionAggregate {
  kWeightedSum,  ///< sum_c w_c q_c / sum_c w_c: the initial curve scores 1
  kMax,          ///< max_c q_c, the worst-served train (weights not used)
  kQuantile,     ///< the weighted lower quantile at the level (weighted_lower_quantile)
  kCvar,         ///< the conditional value at risk at the level (weighted_cvar)
};
std::optional<ConditionAggregate> condition_aggregate_from_name(const std::string& name);
std::string_view to_string(ConditionAggregate aggregate);
/// Whether the aggregate takes a level (quantile and cvar do).
bool has_level(ConditionAggregate aggregate);

/// An aggregate with its level: the case's "aggregate" and "aggregate_level".
struct AggregateRule {
  ConditionAggregate kind = ConditionAggregate::kWeightedSum;
  double level = 0.0;  ///< p or alpha in (0, 1) for quantile and cvar; 0 for the others
};
/// "weighted_sum", "max", "quantile at 0.9", "cvar at 0.9": for reports.
std::string describe(const AggregateRule& rule);

/// A condition as the aggregation sees it.
struct ConditionWeight {
  std::string name;
  double weight = 1.0;  ///< > 0
};

/// "<condition>/<value>", the name of a condition's value in steps.csv and in constraints.
std::string condition_value_name(const std::string& condition, const std::string& value);

/// The aggregate of normalised values `q`, one per condition in `conditions`' order.
double aggregate_values(const std::vector<ConditionWeight>& conditions, const AggregateRule& rule,
                        const std::vector<double>& q);

/// Combines the runs of one candidate, one per condition in `conditions`' order (same
/// coefficients). The result holds every condition's values as "<condition>/<value>" and,
/// for each value named QF* that every condition has finite with a finite positive
/// `references` value (the initial curve's), the aggregate under its plain name ("QF7"),
/// q_c = value_c / reference_c. Its status is that of the first condition whose run failed
/// (derailed, solver_failed, ...), else of the first stopped at its bound (bounded: the
/// aggregates are then lower bounds of the full runs'), else ok, with a message naming the
/// condition; a failed candidate has no aggregates. from_store when every run was;
/// evaluate_s the sum. Throws std::invalid_argument when the sizes differ.
Evaluation combine_conditions(const std::vector<ConditionWeight>& conditions,
                              const AggregateRule& aggregate,
                              const std::vector<std::map<std::string, double>>& references,
                              const std::vector<Evaluation>& runs);

}  // namespace tcopt::coordinator
