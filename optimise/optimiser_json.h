#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/util/json_reader.h"
#include "optimise/condition_aggregate.h"
#include "optimise/design_limit_hold.h"
#include "optimise/objective.h"
#include "optimise/optimised_transitions.h"
#include "optimise/optimiser_settings.h"
#include "optimise/problem.h"
#include "optimise/same_alignment.h"

namespace tcopt::coordinator {

/// Reads an "optimiser" object (docs/optimiser.md) whose dotted path is `path`. Every key is
/// optional and defaults to OptimiserSettings's; unknown keys are rejected; the
/// result is validated. Throws InputError naming "<path>.<field>".
///
///   {"algorithm": "parallel_powell", "max_evaluations": 100, "x_tolerance": 1e-4,
///    "f_tolerance": 1e-10, "initial_step": 0.1, "population_size": 16, "generations": 5,
///    "seed": 1, "starts": 4, "parallel_points": 0, "max_restarts": 3,
///    "restart_tolerance": 1e-3, "global_samples": 0, "global_starts": 1,
///    "penalty": {"initial_weight": 100, "growth_factor": 10, "max_outer_iterations": 6,
///                "feasibility_tolerance": 1e-4}}
OptimiserSettings parse_optimiser_settings(JsonReader& optimiser,
                                           const std::string& path = "optimiser");

/// Reads one objective at `path`: either a value name ("QF7") or
/// {"terms": [{"value": "QF2", "weight": 0.5}, ...], "failure_value": 1e6}. Validated.
Objective parse_objective(const nlohmann::json& value, const std::string& path);

/// Reads an array of limits on named results at `path`:
/// [{"value": "a_max_mps2", "upper": 0.85, "scale": 0.05}, {"value": "...", "lower": ...}].
std::vector<ValueLimit> parse_value_limits(const nlohmann::json& value, const std::string& path);

/// The "optimisation" section of a case: what to minimise and how.
///
///   {"objective": "QF7",                 (or "objectives": [two of them] for nsga2)
///    "constraints": [{"value": "a_max_mps2", "upper": 1.0, "scale": 0.1}],
///    "end_angle_as_clothoid": 1e-3,      (optional: tolerance of that geometric constraint)
///    "y_end_m": {"lower": 0.5, "upper": 0.8, "scale": 0.01},   (optional: bounds on y(L))
///    "same_alignment": {"end_angle_mrad": 0.1, "shift_mm": 10, "centre_station_mm": 50},
///                                        (optional, each key too: the initial curve's circle)
///    "design_limits": {"hold": ["ebo-cant-gradient"]},
///                                        (optional: design limits held as constraints;
///                                         optimise/design_limit_hold.h)
///    "coefficient_sharing": "shared",    (or "separate": each transition its own A'_i)
///    "aggregate": "weighted_sum",        (or "max", "quantile", "cvar"; a case with
///                                         "conditions" only)
///    "aggregate_level": 0.9,             (quantile and cvar only: p or alpha in (0, 1))
///    "optimiser": {...}}
struct OptimisationSpec {
  OptimiserSettings settings;
  /// One objective; two for nsga2.
  std::vector<Objective> objectives;
  /// Limits on named results (traditional criteria).
  std::vector<ValueLimit> value_limits;
  /// Tolerance of "end tangent angle equal to the clothoid's", when switched on (>= 0).
  std::optional<double> end_angle_tolerance;
  /// Bounds on the plan offset y(L) of every optimised transition, m, when switched on.
  struct EndOffsetLimit {
    double lower_m = -std::numeric_limits<double>::infinity();  ///< -inf: none
    double upper_m = std::numeric_limits<double>::infinity();   ///< +inf: none
    double scale_m = 0.01;  ///< a violation is measured in units of this, m, > 0
  };
  std::optional<EndOffsetLimit> end_offset;
  /// How far every optimised transition's circle may move from the initial curve's, when
  /// switched on.
  std::optional<SameAlignmentTolerances> same_alignment;
  /// The design limits held as constraints, when switched on (without: the shipped set is
  /// only checked, in optimum.json).
  std::optional<DesignLimitHold> design_limits;
  /// Whether the route's polynomial transitions share one coefficient vector.
  CoefficientSharing sharing = CoefficientSharing::kShared;
  /// How a case's operating conditions make one value per QF ("aggregate" and
  /// "aggregate_level"; only for a case with "conditions", where it defaults to weighted_sum).
  std::optional<AggregateRule> aggregate;
};

/// Reads "aggregate" and "aggregate_level" of an optimisation section; nullopt when neither is
/// given. quantile and cvar need a level in (0, 1), the others refuse one. Throws InputError
/// naming the field and what it allows.
std::optional<AggregateRule> parse_condition_aggregate(JsonReader& section);

/// Reads and validates the section (fields named by the reader's path); unknown keys are
/// rejected. The objective count must suit the algorithm.
OptimisationSpec parse_optimisation_section(JsonReader& section);

}  // namespace tcopt::coordinator
