#pragma once
// Design limits held by an optimisation (docs/optimiser.md, "Design limits as constraints"):
// each held limit, at each train speed it depends on, becomes a constraint of the moving
// penalty on the candidate's curve, computed from its geometry without simulating, as
// "same_alignment"'s are; and optimum.json's record of every limit of the set.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "alignment/setting_out.h"
#include "common/case/case.h"
#include "optimise/design_limit_hold.h"
#include "optimise/optimised_transitions.h"
#include "optimise/problem.h"

namespace tcopt::coordinator {

/// The trains the limits are checked for: each operating condition's speed under its name,
/// or the case's speed under "" for a case without conditions.
std::vector<alignment::SpeedCondition> design_limit_speeds(const cases::Case& c);

/// What the moving penalty keeps and what the log records.
struct DesignLimitTerms {
  /// One per held limit and speed: "largest value - limit + tolerance <= 0", SI, a violation
  /// counted in the limit's own unit (1 mm/m for a limit in mm/m), tightened by the penalty's
  /// feasibility tolerance in that unit, so that a point the penalty accepts as feasible
  /// meets the limit itself.
  std::vector<CoefficientConstraint> constraints;
  /// One per held limit and speed: the curve's largest value in the limit's unit,
  /// "<id>_max_<unit>" ("ebo-cant-gradient_max_mm_per_m"; "<id>.<condition>_max_<unit>" for a
  /// speed-dependent quantity in a case with conditions).
  std::vector<CoefficientValue> values;
};

/// The terms of `hold`'s held limits on `route` (the case's) with `transitions` varied, each
/// largest value over the route on the grid of hold.step_m, trimmed as simulated; only the
/// transitions are measured again per point, since no other section's values depend on the
/// coefficients. Throws InputError naming "<path>.hold[i]" for a limit that no shape of the
/// transitions can hold (alignment::least_maximum: a straight or circle that exceeds it, or
/// a transition whose mean rate already does).
DesignLimitTerms design_limit_terms(const OptimisedTransitions& transitions,
                                    const track::RouteSpec& route,
                                    const std::vector<alignment::SpeedCondition>& speeds,
                                    double gravity, const DesignLimitHold& hold,
                                    double feasibility_tolerance, const std::string& path);

/// The value name's unit part: "mm/m" -> "mm_per_m", "m/s^2" -> "mps2", "1" -> "".
std::string unit_token(const std::string& unit);

/// optimum.json's "design_limits": the set's name, step_m, the held ids, and every limit of
/// the set checked on the initial curve and on the optimum (alignment::checks_json, each
/// with "held"), free vectors `initial` and `optimum`; each initial check also has
/// "least_possible", alignment::least_maximum in the limit's unit.
nlohmann::json design_limits_json(const OptimisedTransitions& transitions,
                                  const track::RouteSpec& route,
                                  const std::vector<alignment::SpeedCondition>& speeds,
                                  double gravity, const DesignLimitHold& hold,
                                  const std::vector<double>& initial,
                                  const std::vector<double>& optimum);

}  // namespace tcopt::coordinator
