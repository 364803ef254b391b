#include "optimise/problem.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/util/csv_writer.h"
#include "common/util/input_error.h"

namespace tcopt::coordinator {
namespace {

void require_point(const std::string& field, const std::vector<double>& point, std::size_t n) {
  if (point.size() != n) {
    throw InputError(field, "has " + std::to_string(point.size()) + " coefficients, the problem " +
                                std::to_string(n));
  }
  for (std::size_t i = 0; i < n; ++i)
    require_finite(field + "[" + std::to_string(i) + "]", point[i]);
}

void require_inside(const std::string& field, const std::vector<double>& point,
                    const OptimisationProblem& problem) {
  for (std::size_t i = 0; i < point.size(); ++i) {
    if (point[i] < problem.lower[i] || point[i] > problem.upper[i]) {
      throw InputError(field + "[" + std::to_string(i) + "]",
                       "must lie within the bounds [" + format_number(problem.lower[i]) + ", " +
                           format_number(problem.upper[i]) + "] for a population method, got " +
                           format_number(point[i]));
    }
  }
}

void add(Violation& v, double amount) {
  if (amount <= 0.0) return;
  v.sum_of_squares += amount * amount;
  v.largest = std::max(v.largest, amount);
}

}  // namespace

void OptimisationProblem::validate(Algorithm algorithm) const {
  const std::size_t n = lower.size();
  if (n == 0) throw InputError("problem.lower", "needs at least one free coefficient");
  if (upper.size() != n) {
    throw InputError("problem.upper", "has " + std::to_string(upper.size()) +
                                          " bounds, problem.lower " + std::to_string(n));
  }
  if (coefficient_names.size() != n) {
    throw InputError("problem.coefficient_names",
                     "has " + std::to_string(coefficient_names.size()) + " names for " +
                         std::to_string(n) + " coefficients");
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::string index = "[" + std::to_string(i) + "]";
    require_finite("problem.lower" + index, lower[i]);
    require_finite("problem.upper" + index, upper[i]);
    if (!(upper[i] > lower[i])) {
      throw InputError("problem.upper" + index, "must be > problem.lower" + index + " = " +
                                                    format_number(lower[i]) + ", got " +
                                                    format_number(upper[i]));
    }
  }
  require_point("problem.initial", initial, n);
  for (std::size_t s = 0; s < extra_starts.size(); ++s) {
    require_point("problem.extra_starts[" + std::to_string(s) + "]", extra_starts[s], n);
  }
  const std::size_t wanted = algorithm == Algorithm::kNsga2 ? 2 : 1;
  if (objectives.size() != wanted) {
    throw InputError(
        "problem.objectives",
        std::string(algorithm == Algorithm::kNsga2 ? "the Pareto mode (nsga2)" : "this algorithm") +
            " needs " + std::to_string(wanted) + " objective(s), got " +
            std::to_string(objectives.size()));
  }
  for (std::size_t k = 0; k < objectives.size(); ++k) {
    objectives[k].validate("problem.objectives[" + std::to_string(k) + "]");
  }
  for (std::size_t j = 0; j < value_limits.size(); ++j) {
    const ValueLimit& limit = value_limits[j];
    const std::string field = "problem.value_limits[" + std::to_string(j) + "]";
    if (limit.value_name.empty()) throw InputError(field + ".value_name", "must not be empty");
    if (std::isnan(limit.lower) || std::isnan(limit.upper) || !(limit.lower <= limit.upper) ||
        (std::isinf(limit.lower) && std::isinf(limit.upper))) {
      throw InputError(field, "needs lower <= upper with at least one finite, got [" +
                                  format_number(limit.lower) + ", " + format_number(limit.upper) +
                                  "]");
    }
    require_positive(field + ".scale", limit.scale);
  }
  for (std::size_t j = 0; j < coefficient_constraints.size(); ++j) {
    const std::string field = "problem.coefficient_constraints[" + std::to_string(j) + "]";
    if (!coefficient_constraints[j].function) throw InputError(field + ".function", "is empty");
    require_positive(field + ".scale", coefficient_constraints[j].scale);
  }
  for (std::size_t j = 0; j < coefficient_values.size(); ++j) {
    const std::string field = "problem.coefficient_values[" + std::to_string(j) + "]";
    if (coefficient_values[j].name.empty()) throw InputError(field + ".name", "is empty");
    if (!coefficient_values[j].function) throw InputError(field + ".function", "is empty");
  }
  const bool population = algorithm == Algorithm::kPso || algorithm == Algorithm::kGaco ||
                          algorithm == Algorithm::kHybrid || algorithm == Algorithm::kNsga2 ||
                          algorithm == Algorithm::kAsyncDe;
  if (population) require_inside("problem.initial", initial, *this);
}

Violation measure_violation(const OptimisationProblem& problem,
                            const std::vector<double>& coefficients, const Evaluation& evaluation) {
  Violation v;
  for (std::size_t i = 0; i < problem.dimension(); ++i) {
    const double width = problem.upper[i] - problem.lower[i];
    add(v, (problem.lower[i] - coefficients[i]) / width);
    add(v, (coefficients[i] - problem.upper[i]) / width);
  }
  for (const CoefficientConstraint& c : problem.coefficient_constraints) {
    const double g = c.function(coefficients);
    if (!std::isfinite(g)) {
      throw std::domain_error("constraint " + c.name + " is not finite at a finite point");
    }
    add(v, g / c.scale);
  }
  if (evaluation.status == sim::RunStatus::kOk) {
    for (const ValueLimit& limit : problem.value_limits) {
      const auto it = evaluation.values.find(limit.value_name);
      if (it == evaluation.values.end() || !std::isfinite(it->second)) continue;
      add(v, (limit.lower - it->second) / limit.scale);
      add(v, (it->second - limit.upper) / limit.scale);
    }
  }
  return v;
}

}  // namespace tcopt::coordinator
