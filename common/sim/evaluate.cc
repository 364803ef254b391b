#include "common/sim/evaluate.h"

#include <string>

#include "common/sim/contact_geometry_cache.h"
#include "common/track/criteria.h"
#include "common/util/input_error.h"
#include "common/vehicle/track_route_geometry.h"

namespace tcopt::sim {

track::RouteSpec route_with_coefficients(const cases::Case& c,
                                         std::span<const double> coefficients) {
  track::RouteSpec spec = c.route;
  if (coefficients.empty()) return spec;
  int replaced = 0;
  for (track::SectionSpec& section : spec.sections) {
    if (section.kind != track::SectionKind::kTransition ||
        section.shape.family != track::ShapeFamily::kPolynomial) {
      continue;
    }
    track::PolynomialSpec& poly = section.shape.polynomial;
    if (poly.coefficients.size() != coefficients.size()) {
      throw InputError("coefficients", "expected " + std::to_string(poly.coefficients.size()) +
                                           " values (one per term of the case's polynomial), got " +
                                           std::to_string(coefficients.size()));
    }
    poly.coefficients.assign(coefficients.begin(), coefficients.end());
    ++replaced;
  }
  if (replaced == 0) {
    throw InputError("coefficients", "the case has no polynomial transition to take them");
  }
  return spec;
}

Evaluation evaluate(const cases::Case& c, std::span<const double> coefficients,
                    const std::function<void(const RunSample&)>& on_output,
                    const std::optional<QfBound>& bound) {
  const track::Route route(route_with_coefficients(c, coefficients));
  const vehicle::TrackRouteGeometry geometry(route);
  const auto contact = shared_contact_geometry(c.vehicle, c.track);
  // The realisation depends on the route's length only, so every candidate of an
  // optimisation runs on the same rails (common random numbers) and builds them once.
  const std::shared_ptr<const track::Irregularities> irregularities =
      c.track.irregularities ? track::shared_irregularities(*c.track.irregularities, route.length())
                             : nullptr;
  Evaluation e;
  const RunInputs inputs{geometry, route.length(), c.speed,   c.vehicle, c.track,
                         *contact, c.simulation,   c.gravity, bound,     irregularities.get()};
  e.run = run_simulation(inputs, on_output);
  const track::CriteriaMaxima m = track::criteria_maxima(route, c.speed, 0.05, c.gravity);
  e.criteria = {{"a_mps2", m.a.value},
                {"psi_mps3", m.jerk.value},
                {"d2a_mps4", m.d2a_dt2.value},
                {"i", m.i.value},
                {"f_mps", m.f.value},
                {"max_y_over_q", e.run.max_y_over_q},
                {"max_relative_lateral_m", e.run.max_relative_lateral_m},
                {"max_body_accelerometer_mps2", e.run.max_body_specific_force_mps2}};
  return e;
}

}  // namespace tcopt::sim
