#pragma once
// Which design limits (alignment/design_limits.h) an optimisation holds as constraints: the
// "design_limits" object of a case's optimisation section (docs/optimiser.md, "Design limits
// as constraints").

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "alignment/design_limits.h"

namespace tcopt::coordinator {

/// Largest grid step of the maxima a case may set, m: coarser would miss a transition's peak.
inline constexpr double kMaxDesignLimitStepM = 1.0;

struct DesignLimitHold {
  /// The set: the shipped cases/design-limits.json, or the case's own "limits".
  alignment::DesignLimits limits;
  /// Ids of `limits` held as constraints, unique, in the case's order; empty: only recorded.
  std::vector<std::string> held;
  /// Grid of the maxima along the route, m, in (0, kMaxDesignLimitStepM] (the step of
  /// `tcopt curve --criteria-step-m`).
  double step_m = 0.01;
};

/// The shipped set, nothing held: what optimum.json checks a case without "design_limits" with.
DesignLimitHold default_design_limit_hold();

/// Reads the "design_limits" value at `path` ("optimisation.design_limits"):
///
///   {"hold": ["ebo-cant-gradient", "literature-psi"],   (ids of the set, at least one)
///    "limits": [{"id": ..., "quantity": ..., "max": ..., "unit": ..., "source": ...}],
///                                 (optional: the set inline, as a limits file's "limits")
///    "step_m": 0.01}              (optional)
///
/// A "file" key (a limits file's name, relative to the case) is put in place as "limits" by
/// cases::read_self_contained_case; met here it is refused, since a case that reaches the
/// optimiser carries its content. Throws InputError naming the field ("<path>.hold[1]",
/// "<path>.limits[0].unit") for an unknown key, an unknown or repeated id, a limit without a
/// unit or out of range, a step out of range.
DesignLimitHold parse_design_limit_hold(const nlohmann::json& value, const std::string& path);

}  // namespace tcopt::coordinator
