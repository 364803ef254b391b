#include "common/track/circle_alignment.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "common/track/criteria.h"

namespace tcopt::track {

CircleAlignment circle_alignment(const Route& route, int section) {
  if (route.section_kind(section) != SectionKind::kTransition) {
    throw std::invalid_argument("circle_alignment: section " + std::to_string(section) +
                                " is not a transition");
  }
  const double s0 = route.section_begin(section), len = route.section_length(section);
  const bool mirrored = route.section_mirrored(section);
  const double k_lo = route.at_in_section(section, mirrored ? s0 + len : s0, PositionMode::kSkip).k;
  const double k_hi = route.at_in_section(section, mirrored ? s0 : s0 + len, PositionMode::kSkip).k;
  if (k_lo != 0.0 || k_hi == 0.0) {
    throw std::invalid_argument("circle_alignment: transition " + std::to_string(section) +
                                " does not run from a straight to a circle");
  }
  const TransitionGeometry g = transition_geometry(route, section);
  // The frame's y and the heading change carry the curve's side; the circle's position does
  // not depend on it.
  const double side = k_hi > 0.0 ? 1.0 : -1.0;
  CircleAlignment a;
  a.radius = 1.0 / std::abs(k_hi);
  a.end_angle = side * g.heading_change;
  // 1 - cos as 2 sin^2(theta/2): no cancellation at the small angles of a transition.
  const double half_sine = std::sin(0.5 * a.end_angle);
  a.shift = side * g.y_end - a.radius * 2.0 * half_sine * half_sine;
  a.centre_station = g.x_end - a.radius * std::sin(a.end_angle);
  return a;
}

}  // namespace tcopt::track
