#include "optimise/condition_aggregate.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/util/csv_writer.h"
#include "optimise/weighted_risk.h"

namespace tcopt::coordinator {

std::optional<ConditionAggregate> condition_aggregate_from_name(const std::string& name) {
  if (name == "weighted_sum") return ConditionAggregate::kWeightedSum;
  if (name == "max") return ConditionAggregate::kMax;
  if (name == "quantile") return ConditionAggregate::kQuantile;
  if (name == "cvar") return ConditionAggregate::kCvar;
  return std::nullopt;
}

std::string_view to_string(ConditionAggregate aggregate) {
  switch (aggregate) {
    case ConditionAggregate::kWeightedSum:
      return "weighted_sum";
    case ConditionAggregate::kMax:
      return "max";
    case ConditionAggregate::kQuantile:
      return "quantile";
    case ConditionAggregate::kCvar:
      return "cvar";
  }
  return "weighted_sum";
}

bool has_level(ConditionAggregate aggregate) {
  return aggregate == ConditionAggregate::kQuantile || aggregate == ConditionAggregate::kCvar;
}

std::string describe(const AggregateRule& rule) {
  std::string text(to_string(rule.kind));
  if (has_level(rule.kind)) text += " at " + format_number(rule.level);
  return text;
}

double aggregate_values(const std::vector<ConditionWeight>& conditions, const AggregateRule& rule,
                        const std::vector<double>& q) {
  if (q.empty() || q.size() != conditions.size()) {
    throw std::invalid_argument("aggregate_values: " + std::to_string(q.size()) + " values for " +
                                std::to_string(conditions.size()) + " conditions");
  }
  std::vector<double> weights;
  for (const ConditionWeight& c : conditions) weights.push_back(c.weight);
  switch (rule.kind) {
    case ConditionAggregate::kWeightedSum: {
      double sum = 0.0;
      for (std::size_t c = 0; c < q.size(); ++c) sum += weights[c] * q[c];
      return sum / total_weight(weights);
    }
    case ConditionAggregate::kMax:
      return *std::max_element(q.begin(), q.end());
    case ConditionAggregate::kQuantile:
      return weighted_lower_quantile(q, weights, rule.level);
    case ConditionAggregate::kCvar:
      return weighted_cvar(q, weights, rule.level);
  }
  throw std::invalid_argument("aggregate_values: unknown aggregate");
}

std::string condition_value_name(const std::string& condition, const std::string& value) {
  return condition + "/" + value;
}

Evaluation combine_conditions(const std::vector<ConditionWeight>& conditions,
                              const AggregateRule& aggregate,
                              const std::vector<std::map<std::string, double>>& references,
                              const std::vector<Evaluation>& runs) {
  if (conditions.empty() || runs.size() != conditions.size() ||
      references.size() != conditions.size()) {
    throw std::invalid_argument("combine_conditions: " + std::to_string(runs.size()) +
                                " runs and " + std::to_string(references.size()) +
                                " references for " + std::to_string(conditions.size()) +
                                " conditions");
  }
  Evaluation out;
  out.coefficients = runs.front().coefficients;
  out.from_store = true;
  for (std::size_t c = 0; c < runs.size(); ++c) {
    const Evaluation& run = runs[c];
    out.from_store = out.from_store && run.from_store;
    out.evaluate_s += run.evaluate_s;
    for (const auto& [name, value] : run.values) {
      out.values[condition_value_name(conditions[c].name, name)] = value;
    }
    // A failure outranks a run stopped at its bound: it says more about the candidate.
    const bool first_failure =
        run.status != sim::RunStatus::kOk && run.status != sim::RunStatus::kBounded &&
        (out.status == sim::RunStatus::kOk || out.status == sim::RunStatus::kBounded);
    const bool first_bounded =
        run.status == sim::RunStatus::kBounded && out.status == sim::RunStatus::kOk;
    if (first_failure || first_bounded) {
      out.status = run.status;
      out.message = "condition " + conditions[c].name + ": " +
                    std::string(sim::to_string(run.status)) +
                    (run.message.empty() ? "" : ": " + run.message);
    }
  }
  // Stopped runs' QFs are lower bounds of the full runs', and so is their aggregate: every
  // aggregate is non-decreasing in each condition's value.
  if (out.status != sim::RunStatus::kOk && out.status != sim::RunStatus::kBounded) return out;
  for (const auto& [name, first_value] : runs.front().values) {
    if (name.rfind("QF", 0) != 0) continue;
    std::vector<double> q;
    for (std::size_t c = 0; c < runs.size(); ++c) {
      const auto v = runs[c].values.find(name);
      const auto r = references[c].find(name);
      if (v == runs[c].values.end() || r == references[c].end() || !std::isfinite(v->second) ||
          !std::isfinite(r->second) || !(r->second > 0.0))
        break;
      q.push_back(v->second / r->second);
    }
    if (q.size() != runs.size()) continue;
    out.values[name] = aggregate_values(conditions, aggregate, q);
  }
  return out;
}

}  // namespace tcopt::coordinator
