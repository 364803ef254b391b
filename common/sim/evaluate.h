#pragma once

#include <functional>
#include <map>
#include <span>
#include <string>

#include "common/case/case.h"
#include "common/sim/simulation.h"

namespace tcopt::sim {

/// One evaluation of a case: the run's outcome plus the traditional criteria of its route.
struct Evaluation {
  RunResult run;
  /// Maxima of the traditional criteria along the route ("a_mps2", "psi_mps3", "d2a_mps4",
  /// "i", "f_mps") and the run's own extremes ("max_y_over_q", "max_relative_lateral_m",
  /// "max_body_accelerometer_mps2").
  std::map<std::string, double> criteria;
};

/// The case's route with `coefficients` (highest order first, seed Sec. 5 convention) put
/// into every polynomial transition; empty keeps the case's own. Throws InputError
/// ("coefficients") when their number does not match the terms or no transition is a
/// polynomial.
track::RouteSpec route_with_coefficients(const cases::Case& c,
                                         std::span<const double> coefficients);

/// Simulates the case (its vehicle, track, speed and simulation settings) with the given
/// coefficients. Never throws for a physical failure (the status says it); throws InputError
/// for invalid coefficients. Thread-safe: every call builds its own objects. `bound`, when
/// set, makes it a bounded evaluation (RunInputs::stop_above).
Evaluation evaluate(const cases::Case& c, std::span<const double> coefficients,
                    const std::function<void(const RunSample&)>& on_output = {},
                    const std::optional<QfBound>& bound = std::nullopt);

}  // namespace tcopt::sim
