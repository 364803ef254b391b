#include "coordinator/report/shape_export.h"

#include <stdexcept>

#include "common/sim/evaluate.h"
#include "common/track/route.h"
#include "common/util/csv_writer.h"

namespace tcopt::coordinator::report {
namespace {

int first_polynomial_transition(const track::RouteSpec& spec) {
  for (std::size_t i = 0; i < spec.sections.size(); ++i) {
    if (spec.sections[i].kind == track::SectionKind::kTransition &&
        spec.sections[i].shape.family == track::ShapeFamily::kPolynomial) {
      return static_cast<int>(i);
    }
  }
  throw std::invalid_argument("write_transition_shapes: the route has no polynomial transition");
}

}  // namespace

void write_transition_shapes(const cases::Case& c, const std::vector<TabulatedCurve>& curves,
                             const std::string& path, int points) {
  if (points < 2) throw std::invalid_argument("write_transition_shapes: points < 2");
  const int section = first_polynomial_transition(c.route);
  CsvWriter csv(path, {"evaluation", "l_m", "x_m", "y_m", "k_1pm", "h_m", "dh_ds"});
  for (const TabulatedCurve& curve : curves) {
    const track::Route route(sim::route_with_coefficients(c, curve.coefficients));
    const double begin = route.section_begin(section);
    const double length = route.section_length(section);
    for (int p = 0; p < points; ++p) {
      const double l = length * p / (points - 1);
      const track::TrackPoint t = route.at_in_section(section, begin + l);
      csv.row({static_cast<double>(curve.evaluation), l, t.x, t.y, t.k, t.h, t.dh_ds});
    }
  }
}

}  // namespace tcopt::coordinator::report
