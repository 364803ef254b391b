#pragma once

#include <string>
#include <vector>

#include "common/case/case.h"

namespace tcopt::coordinator::report {

/// One curve to tabulate: the coefficients A'_i of the case's polynomial (highest order
/// first) and a number identifying it (the evaluation number of a search).
struct TabulatedCurve {
  int evaluation = 0;
  std::vector<double> coefficients;
};

/// Writes the geometry of the case's first polynomial transition for every curve, sampled
/// at `points` (>= 2) equally spaced positions from its start to its end, as CSV with the
/// columns evaluation, l_m (from the transition's start), x_m, y_m (plan position in the
/// route's frame), k_1pm (plan curvature), h_m (cant), dh_ds (ramp slope, dimensionless).
/// Curvature and cant are those the simulation uses (trimmed to [0, 1/R] and [0, H]).
/// Throws InputError for coefficients the case's polynomial cannot take.
void write_transition_shapes(const cases::Case& c, const std::vector<TabulatedCurve>& curves,
                             const std::string& path, int points = 206);

}  // namespace tcopt::coordinator::report
