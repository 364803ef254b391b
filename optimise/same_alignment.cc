#include "optimise/same_alignment.h"

#include <cmath>
#include <functional>
#include <memory>

#include "common/util/csv_writer.h"
#include "common/util/input_error.h"

namespace tcopt::coordinator {
namespace {

constexpr double kMilli = 1e-3;

/// The case and the transitions every function of a point measures against, shared by them.
struct Measured {
  OptimisedTransitions transitions;
  track::RouteSpec route;
};

/// `spec` with every optimised transition trimmed, as the simulation treats it.
track::RouteSpec trimmed(track::RouteSpec spec, const OptimisedTransitions& transitions) {
  for (const auto& tr : transitions.transitions()) {
    spec.sections[static_cast<std::size_t>(tr.section)].shape.polynomial.out_of_range =
        track::OutOfRangePolicy::kTrim;
  }
  return spec;
}

std::vector<track::CircleAlignment> alignments_of(const track::RouteSpec& spec,
                                                  const OptimisedTransitions& transitions) {
  const track::Route route(trimmed(spec, transitions));
  std::vector<track::CircleAlignment> out;
  for (const auto& tr : transitions.transitions()) {
    out.push_back(track::circle_alignment(route, tr.section));
  }
  return out;
}

void require_straight_to_circle(const OptimisedTransitions& transitions,
                                const track::RouteSpec& route, const std::string& path) {
  // Beyond the route's ends there is no neighbour: neither a straight nor a circle.
  const auto kind = [&route](std::size_t i) {
    return i < route.sections.size() ? route.sections[i].kind : track::SectionKind::kTransition;
  };
  for (const auto& tr : transitions.transitions()) {
    const auto i = static_cast<std::size_t>(tr.section);
    const track::SectionKind before = i > 0 ? kind(i - 1) : track::SectionKind::kTransition;
    const track::SectionKind after = kind(i + 1);
    const bool straight_to_circle =
        (before == track::SectionKind::kStraight && after == track::SectionKind::kCircle) ||
        (before == track::SectionKind::kCircle && after == track::SectionKind::kStraight);
    if (!straight_to_circle) {
      throw InputError(path,
                       "needs every optimised transition to join a straight to a circle "
                       "(the shift is measured from the straight); " +
                           tr.path + " does not");
    }
  }
}

/// One measured quantity of a transition's circle alignment, SI.
struct Quantity {
  const char* label;       ///< in constraint names
  const char* field;       ///< its tolerance's key in the case
  const char* value_name;  ///< recorded change, in `unit`
  const char* unit;        ///< "mrad" or "mm": 1e-3 of the SI unit
  double track::CircleAlignment::*member;
  std::optional<double> SameAlignmentTolerances::*tolerance;
};

constexpr Quantity kQuantities[] = {
    {"end angle", "end_angle_mrad", "end_angle_change_mrad", "mrad",
     &track::CircleAlignment::end_angle, &SameAlignmentTolerances::end_angle_rad},
    {"shift", "shift_mm", "shift_change_mm", "mm", &track::CircleAlignment::shift,
     &SameAlignmentTolerances::shift_m},
    {"centre station", "centre_station_mm", "centre_station_change_mm", "mm",
     &track::CircleAlignment::centre_station, &SameAlignmentTolerances::centre_station_m},
};

}  // namespace

void validate(const SameAlignmentTolerances& tolerances, const std::string& path) {
  bool any = false;
  for (const Quantity& q : kQuantities) {
    const auto& tolerance = tolerances.*q.tolerance;
    if (!tolerance) continue;
    any = true;
    // Reported in the unit the case gives it in.
    const double given = *tolerance / kMilli;
    if (!(std::isfinite(given) && given >= 0.0)) {
      throw InputError(path + "." + q.field, std::string("must be a number >= 0 (") + q.unit +
                                                 "), got " + format_number(given));
    }
  }
  if (!any) {
    throw InputError(path, "needs at least one of end_angle_mrad, shift_mm, centre_station_mm");
  }
}

std::vector<track::CircleAlignment> initial_alignments(const OptimisedTransitions& transitions,
                                                       const track::RouteSpec& route) {
  return alignments_of(route, transitions);
}

SameAlignmentTerms same_alignment(const OptimisedTransitions& transitions,
                                  const track::RouteSpec& route,
                                  const SameAlignmentTolerances& tolerances,
                                  const std::string& path) {
  validate(tolerances, path);
  require_straight_to_circle(transitions, route, path);
  const std::vector<track::CircleAlignment> initial = initial_alignments(transitions, route);
  const std::size_t count = transitions.transitions().size();
  const auto measured = std::make_shared<const Measured>(Measured{transitions, route});
  // Every function of the point builds its own route: a route costs far less than a
  // simulation, and a shared memo would need locking under multi-start's threads.
  auto change = [measured](std::size_t t, double track::CircleAlignment::*member,
                           double reference) {
    return [measured, t, member, reference](const std::vector<double>& x) {
      const Measured& m = *measured;
      return alignments_of(m.transitions.route_with(m.route, x), m.transitions)[t].*member -
             reference;
    };
  };
  SameAlignmentTerms terms;
  for (std::size_t t = 0; t < count; ++t) {
    const std::string prefix = count > 1 ? "T" + std::to_string(t + 1) + "." : "";
    for (const Quantity& q : kQuantities) {
      const std::function<double(const std::vector<double>&)> delta =
          change(t, q.member, initial[t].*q.member);
      terms.values.push_back({prefix + q.value_name,
                              [delta](const std::vector<double>& x) { return delta(x) / kMilli; }});
      const auto& tolerance = tolerances.*q.tolerance;
      if (!tolerance) continue;
      const double tol = *tolerance;
      const std::string limit = format_number(tol / kMilli) + " " + q.unit;
      terms.constraints.push_back(
          {prefix + q.label + " - initial's <= " + limit,
           [delta, tol](const std::vector<double>& x) { return delta(x) - tol; }, kMilli});
      terms.constraints.push_back(
          {prefix + q.label + " - initial's >= -" + limit,
           [delta, tol](const std::vector<double>& x) { return -delta(x) - tol; }, kMilli});
    }
  }
  return terms;
}

nlohmann::json same_alignment_json(const OptimisedTransitions& transitions,
                                   const track::RouteSpec& route,
                                   const SameAlignmentTolerances& tolerances) {
  nlohmann::json given = nlohmann::json::object();
  for (const Quantity& q : kQuantities) {
    const auto& tolerance = tolerances.*q.tolerance;
    if (tolerance) given[q.field] = *tolerance / kMilli;
  }
  const std::vector<track::CircleAlignment> initial = initial_alignments(transitions, route);
  nlohmann::json curves = nlohmann::json::array();
  for (std::size_t t = 0; t < initial.size(); ++t) {
    curves.push_back({{"transition", transitions.transitions()[t].path},
                      {"radius_m", initial[t].radius},
                      {"end_angle_mrad", initial[t].end_angle / kMilli},
                      {"shift_mm", initial[t].shift / kMilli},
                      {"centre_station_m", initial[t].centre_station}});
  }
  return {{"tolerances", given}, {"initial", curves}};
}

}  // namespace tcopt::coordinator
