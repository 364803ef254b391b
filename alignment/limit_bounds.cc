#include "alignment/limit_bounds.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "alignment/design_limits.h"
#include "common/track/criteria.h"

namespace tcopt::alignment {
namespace {

/// A rate's primitive (the cant h or the unbalanced acceleration a) and the factor that
/// turns the primitive's change per metre into the rate: 1 for dh/ds, v for dh/dt, v for
/// psi = da/dt, 2b v / g for dI/dt.
struct Rate {
  bool of_cant = true;
  double factor = 1.0;
};

bool rate_of(const std::string& quantity, double speed, double gravity, double two_b, Rate& rate) {
  if (quantity == "cant_gradient")
    rate = {true, 1.0};
  else if (quantity == "cant_rate" || quantity == "f")
    rate = {true, speed};
  else if (quantity == "psi")
    rate = {false, speed};
  else if (quantity == "cant_deficiency_rate")
    rate = {false, two_b * speed / gravity};
  else
    return false;
  return true;
}

/// The least largest value over free section `sec`.
double free_section_bound(const track::Route& route, int sec, const std::string& quantity,
                          double speed, double gravity) {
  const double s0 = route.section_begin(sec), len = route.section_length(sec);
  const double two_b = route.rail_head_distance();
  const track::TrackPoint p0 = route.at_in_section(sec, s0, track::PositionMode::kSkip);
  const track::TrackPoint p1 = route.at_in_section(sec, s0 + len, track::PositionMode::kSkip);
  Rate rate;
  if (!rate_of(quantity, speed, gravity, two_b, rate)) {
    return std::max(quantity_at(quantity, p0, speed, gravity, two_b),
                    quantity_at(quantity, p1, speed, gravity, two_b));
  }
  const double change = rate.of_cant ? p1.h - p0.h
                                     : track::criteria_at(p1, speed, gravity).a -
                                           track::criteria_at(p0, speed, gravity).a;
  return rate.factor * std::abs(change) / len;
}

}  // namespace

LeastMaximum least_maximum(const track::Route& route, const std::vector<int>& free_sections,
                           const std::string& quantity, double speed, double gravity, double step) {
  for (int sec : free_sections) {
    if (sec < 0 || sec >= route.section_count()) {
      throw std::invalid_argument("least_maximum: no section " + std::to_string(sec));
    }
  }
  const auto is_free = [&](int sec) {
    return std::find(free_sections.begin(), free_sections.end(), sec) != free_sections.end();
  };
  // The sections no shape changes first: where a transition's end value only equals a
  // circle's, the circle is what sets it.
  LeastMaximum out;
  for (int sec = 0; sec < route.section_count(); ++sec) {
    if (is_free(sec)) continue;
    const double v = section_maximum(route, sec, quantity, speed, gravity, step);
    if (v > out.value) out = {v, sec};
  }
  for (int sec : free_sections) {
    const double v = free_section_bound(route, sec, quantity, speed, gravity);
    if (v > out.value * (1.0 + 1e-9)) out = {v, sec};
  }
  return out;
}

}  // namespace tcopt::alignment
