#pragma once

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "optimise/batch_evaluator.h"
#include "optimise/objective.h"
#include "optimise/optimiser_settings.h"

namespace tcopt::coordinator {

/// An inequality constraint on a named result of the evaluation (e.g. a traditional
/// criterion "a_max_mps2" <= 0.85): lower <= values[value_name] <= upper.
struct ValueLimit {
  /// The named result, in its unit.
  std::string value_name;
  /// Lowest allowed value (same unit); -inf for none.
  double lower = -std::numeric_limits<double>::infinity();
  /// Highest allowed value (same unit); +inf for none.
  double upper = std::numeric_limits<double>::infinity();
  /// A violation is measured in units of `scale` (same unit as the value). > 0.
  double scale = 1.0;
};

/// An inequality constraint computed from the coefficients alone (e.g. a geometric one):
/// function(A') <= 0.
struct CoefficientConstraint {
  /// Name for messages and logs.
  std::string name;
  /// g(A'), finite for every finite A'.
  std::function<double(const std::vector<double>&)> function;
  /// A violation is measured in units of `scale` (same unit as g). > 0.
  double scale = 1.0;
};

/// A named quantity of the coefficients alone, recorded with every evaluation (a column of
/// steps.csv, an entry of optimum.json's "values") so that the quantity a geometric
/// constraint bounds can be read beside the results. Value limits and objectives see only
/// the evaluation's own values, never these.
struct CoefficientValue {
  /// Its name among the values, with its unit unless SI (e.g. "shift_change_mm").
  std::string name;
  /// v(A'), finite for every finite A'.
  std::function<double(const std::vector<double>&)> function;
};

/// What to optimise: the free coefficients, their bounds b_i < A'_i < c_i, the starting
/// points, the objective(s) and any extra constraints. A plain value (pagmo style).
struct OptimisationProblem {
  /// One name per free coefficient (e.g. "A9", "A8" ...), used as CSV columns.
  std::vector<std::string> coefficient_names;
  /// b_i, finite.
  std::vector<double> lower;
  /// c_i, finite, > b_i.
  std::vector<double> upper;
  /// The starting point (the initial curve). It may violate the bounds: the moving penalty
  /// brings a local method back inside. Population methods need it inside the bounds.
  std::vector<double> initial;
  /// Further starting points for multi-start (other known curves); random points within
  /// the bounds make up the rest.
  std::vector<std::vector<double>> extra_starts;
  /// One objective; exactly two for the Pareto mode (NSGA-II).
  std::vector<Objective> objectives;
  /// Extra constraints on named results.
  std::vector<ValueLimit> value_limits;
  /// Extra constraints on the coefficients.
  std::vector<CoefficientConstraint> coefficient_constraints;
  /// Quantities of the coefficients recorded with every evaluation.
  std::vector<CoefficientValue> coefficient_values;

  std::size_t dimension() const { return lower.size(); }

  /// Throws InputError naming "problem.<field>" when the problem does not suit `algorithm`.
  void validate(Algorithm algorithm) const;
};

/// How far a point lies outside the feasible set. Each constraint's violation is
/// normalised: bounds by the bound width c_i - b_i, the others by their scale.
struct Violation {
  double sum_of_squares = 0.0;  ///< sum_j v_j^2, the exterior penalty's measure
  double largest = 0.0;         ///< max_j v_j, compared with the feasibility tolerance
};

/// The violation of `coefficients` and of `evaluation`'s named results. Value limits are
/// skipped for a run that did not finish ok (its objective is already the failure value)
/// or that lacks the value.
Violation measure_violation(const OptimisationProblem& problem,
                            const std::vector<double>& coefficients, const Evaluation& evaluation);

}  // namespace tcopt::coordinator
