#pragma once
// How low a design limit's quantity can go on a route whose transitions may take any shape:
// what `tcopt optimise` checks before it holds a limit as a constraint (docs/optimiser.md,
// "Design limits as constraints"), so that a limit no shape can meet is refused at once
// rather than found infeasible after the whole evaluation budget.

#include <string>
#include <vector>

#include "common/track/route.h"

namespace tcopt::alignment {

/// A lower bound of max |quantity| along the route, SI, and the section that sets it.
struct LeastMaximum {
  double value = 0.0;
  int section = 0;
};

/// The least largest |quantity| (design_limits.h) at train speed `speed` (m/s) over every shape
/// of the transitions `free_sections` that keeps their values at both ends (the polynomial's
/// normalisation keeps k and h there): over the other sections, which no shape changes, their
/// largest value on a grid of at most `step` m with both section ends; over each free section
/// the mean value theorem's bound. A rate (cant_gradient and cant_rate, f of the cant h;
/// psi and cant_deficiency_rate of the unbalanced acceleration a) is somewhere at least the
/// change of its primitive over the section divided by the section's length (or its running
/// time); cant, cant_deficiency and a are at least their values at the section's ends.
/// Throws std::invalid_argument for an unknown quantity or a section outside the route.
LeastMaximum least_maximum(const track::Route& route, const std::vector<int>& free_sections,
                           const std::string& quantity, double speed, double gravity, double step);

}  // namespace tcopt::alignment
