#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/track/circle_alignment.h"
#include "common/track/route.h"
#include "optimise/optimised_transitions.h"
#include "optimise/problem.h"

namespace tcopt::coordinator {

/// How far an optimised transition's circle alignment (track::CircleAlignment) may move from
/// the initial curve's: the case's own curves, so that an optimum is a better curve on the
/// same alignment rather than another route (docs/optimiser.md, "The same alignment"). Each
/// tolerance is optional and >= 0; SI.
struct SameAlignmentTolerances {
  std::optional<double> end_angle_rad;     ///< |theta(L) - theta_0(L)|
  std::optional<double> shift_m;           ///< |p - p_0|
  std::optional<double> centre_station_m;  ///< |x_c - x_c0|
};

/// Throws InputError naming "<path>.end_angle_mrad", "<path>.shift_mm" or
/// "<path>.centre_station_mm" for a tolerance that is negative or not finite (in that unit),
/// and naming `path` when none is given.
void validate(const SameAlignmentTolerances& tolerances, const std::string& path);

/// What the moving penalty keeps and what the log records.
struct SameAlignmentTerms {
  /// Two constraints (above and below) per tolerance and transition, each in units of 1 mrad
  /// or 1 mm: "end angle - initial's <= 0.1 mrad", "shift - initial's >= -10 mm", ...
  std::vector<CoefficientConstraint> constraints;
  /// Per transition the three changes, whether or not held: "end_angle_change_mrad",
  /// "shift_change_mm", "centre_station_change_mm" (prefixed "T1.", "T2." along the route
  /// when there are several transitions).
  std::vector<CoefficientValue> values;
};

/// The terms for every transition of `transitions`, found in `route` (the case's route):
/// each point's curves are measured on the route with them, trimmed as simulated, against
/// the case's own curves measured the same way. Throws InputError naming `path` when a
/// transition does not run from a straight to a circle, and as validate() does.
SameAlignmentTerms same_alignment(const OptimisedTransitions& transitions,
                                  const track::RouteSpec& route,
                                  const SameAlignmentTolerances& tolerances,
                                  const std::string& path);

/// The case's own curves' circle alignments, one per transition of `transitions`, trimmed as
/// simulated. Precondition: as same_alignment() requires.
std::vector<track::CircleAlignment> initial_alignments(const OptimisedTransitions& transitions,
                                                       const track::RouteSpec& route);

/// optimum.json's "same_alignment": the tolerances given (end_angle_mrad, shift_mm,
/// centre_station_mm) and per transition (its shape's path) the initial curve's radius_m,
/// end_angle_mrad, shift_mm and centre_station_m, from which the recorded changes count.
nlohmann::json same_alignment_json(const OptimisedTransitions& transitions,
                                   const track::RouteSpec& route,
                                   const SameAlignmentTolerances& tolerances);

}  // namespace tcopt::coordinator
