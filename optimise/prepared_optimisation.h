#pragma once
// A case read and checked for optimisation, before anything is evaluated: what `tcopt
// optimise` runs, and what the coordinator checks a hosted optimisation's submission with
// (the same parsers, so both refuse the same fields the same way).

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/case/case.h"
#include "optimise/condition_aggregate.h"
#include "optimise/optimised_transitions.h"
#include "optimise/optimiser_json.h"
#include "optimise/problem.h"

namespace tcopt::coordinator {

/// A case read and checked for optimisation: nothing has been evaluated yet.
struct PreparedOptimisation {
  nlohmann::json job_case;  ///< the case without its "optimisation" section (what jobs carry)
  cases::Case parsed;       ///< job_case parsed
  OptimisationSpec spec;
  std::shared_ptr<const OptimisedTransitions> transitions;
  OptimisationProblem problem;  ///< validated for spec.settings.algorithm
  /// A case with operating conditions: each condition's job case (cases::condition_case of
  /// job_case) and that case parsed, in the case's order; empty for a case of one condition.
  std::vector<nlohmann::json> condition_jobs;
  std::vector<cases::Case> condition_cases;
  AggregateRule aggregate;  ///< weighted_sum unless the section says otherwise
};

/// Reads the case's "optimisation" section (defaults without one: parallel_powell, i_lim 100,
/// QF7), finds its polynomial transitions and builds the problem with the switched-on
/// constraints. `case_content` is self-contained (cases::read_self_contained_case: the vehicle
/// and track files' content in place), `name` the case's default name. Throws InputError
/// naming the field.
PreparedOptimisation prepare_optimisation(const nlohmann::json& case_content,
                                          const std::string& name);

}  // namespace tcopt::coordinator
