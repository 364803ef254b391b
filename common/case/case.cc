#include "common/case/case.h"
#include "common/case/case_file.h"

#include <algorithm>
#include <filesystem>

#include "common/case/case_limits.h"
#include "common/util/input_error.h"
#include "common/vehicle/default_parameters.h"

namespace tcopt::cases {
namespace {

// An integer field that must fit an int (orders and exponents); the range rules are checked
// where the value is used.
int small_integer(const std::string& field, long long value) {
  if (value < -1000000 || value > 1000000) {
    throw InputError(field, "must be a small integer, got " + std::to_string(value));
  }
  return static_cast<int>(value);
}

track::ShapeSpec parse_shape(JsonReader r) {
  track::ShapeSpec s;
  const std::string family = r.string("family");
  const auto f = track::family_from_name(family);
  if (!f) {
    throw InputError(r.field("family"),
                     "must be one of " + track::family_names() + ", got \"" + family + "\"");
  }
  s.family = *f;
  if (s.family == track::ShapeFamily::kPolynomial) {
    track::PolynomialSpec& p = s.polynomial;
    p.order = small_integer(r.field("order"), r.integer("order"));
    p.terms.clear();
    if (r.has("terms")) {
      for (long long t : r.integer_array("terms"))
        p.terms.push_back(small_integer(r.field("terms"), t));
    } else {
      for (int t = p.order; t >= 3; --t) p.terms.push_back(t);
    }
    p.coefficients = r.number_array("coefficients");
    p.tangent_at_end = r.boolean_or("tangent_at_end", false);
    p.selected_term = small_integer(r.field("selected_term"), r.integer_or("selected_term", 0));
    if (r.has("lower_bounds")) p.lower_bounds = r.number_array("lower_bounds");
    if (r.has("upper_bounds")) p.upper_bounds = r.number_array("upper_bounds");
    const std::string policy = r.string_or("out_of_range", "trim");
    if (policy == "trim") {
      p.out_of_range = track::OutOfRangePolicy::kTrim;
    } else if (policy == "reject") {
      p.out_of_range = track::OutOfRangePolicy::kReject;
    } else {
      throw InputError(r.field("out_of_range"),
                       "must be \"trim\" or \"reject\", got \"" + policy + "\"");
    }
  } else if (s.family == track::ShapeFamily::kWienerBogen) {
    s.cg_height = r.number("cg_height_m");
  }
  r.finish();
  return s;
}

track::SectionSpec parse_section(const nlohmann::json& element, const std::string& path) {
  JsonReader outer(element, path);
  int kinds = 0;
  for (const char* key : {"straight", "circle", "transition"}) kinds += outer.has(key) ? 1 : 0;
  if (kinds != 1 || element.size() != 1) {
    throw InputError(path,
                     "must be an object with exactly one key: straight, circle or "
                     "transition, got " +
                         element.dump());
  }
  track::SectionSpec s;
  if (outer.has("straight")) {
    JsonReader r = outer.object("straight");
    s.kind = track::SectionKind::kStraight;
    s.length = r.number("length_m");
    r.finish();
  } else if (outer.has("circle")) {
    JsonReader r = outer.object("circle");
    s.kind = track::SectionKind::kCircle;
    s.length = r.number("length_m");
    s.radius = r.number("radius_m");
    s.cant = r.number("cant_m");
    const std::string direction = r.string_or("direction", "left");
    if (direction == "left") {
      s.direction = track::CurveDirection::kLeft;
    } else if (direction == "right") {
      s.direction = track::CurveDirection::kRight;
    } else {
      throw InputError(r.field("direction"),
                       "must be \"left\" or \"right\", got \"" + direction + "\"");
    }
    r.finish();
  } else {
    JsonReader r = outer.object("transition");
    s.kind = track::SectionKind::kTransition;
    s.length = r.number("length_m");
    s.shape = parse_shape(r.object("shape"));
    r.finish();
  }
  outer.finish();
  return s;
}

track::CriteriaLimits parse_limits(JsonReader r) {
  track::CriteriaLimits l;
  l.a = r.optional_number("a_mps2");
  l.jerk = r.optional_number("psi_mps3");
  l.d2a_dt2 = r.optional_number("d2a_mps4");
  l.f = r.optional_number("f_mps");
  l.i = r.optional_number("i");
  r.finish();
  l.validate("criteria_limits");
  return l;
}

}  // namespace

track::RouteSpec parse_route(JsonReader& r) {
  track::RouteSpec route;
  route.rail_head_distance = r.number_or("rail_head_distance_m", 1.5);
  const nlohmann::json& sections = r.value("sections");
  if (!sections.is_array()) {
    throw InputError(r.field("sections"),
                     std::string("must be an array of sections, got ") + sections.type_name());
  }
  if (sections.size() > kMaxSections) {
    throw InputError(r.field("sections"), "has " + std::to_string(sections.size()) +
                                              " sections, at most " + std::to_string(kMaxSections) +
                                              " allowed");
  }
  double total_m = 0.0;
  for (std::size_t i = 0; i < sections.size(); ++i) {
    const std::string path = r.field("sections") + "[" + std::to_string(i) + "]";
    route.sections.push_back(parse_section(sections[i], path));
    // Checked before the route is built: its tables grow with the length.
    total_m += route.sections.back().length;
    if (!(total_m <= kMaxRouteLength_m)) {
      throw InputError(path, "brings the route to " + std::to_string(total_m) +
                                 " m; the route may be at most " +
                                 std::to_string(kMaxRouteLength_m) + " m long");
    }
  }
  r.finish();
  return route;
}

namespace {

/// The run must lie on the route and stay within the limits of one evaluation.
void check_run_extent(const Case& c, double route_length_m) {
  const auto& s = c.simulation;
  if (!(s.start_m >= 0.0 && s.start_m < route_length_m)) {
    throw InputError("simulation.start_m", std::to_string(s.start_m) + " is outside [0, " +
                                               std::to_string(route_length_m) +
                                               ") (the route's length, m)");
  }
  const double end_m = s.end_m.value_or(route_length_m);
  if (s.end_m && !(*s.end_m <= route_length_m)) {
    throw InputError("simulation.end_m", std::to_string(*s.end_m) + " is beyond the route's end (" +
                                             std::to_string(route_length_m) +
                                             " m); allowed: (start_m + sample_step_m, " +
                                             std::to_string(route_length_m) + "]");
  }
  const double span_m = end_m - s.start_m;
  const double simulated_s = span_m / c.speed;
  if (!(simulated_s <= kMaxSimulatedTime_s)) {
    throw InputError("simulation.end_m", "the run of " + std::to_string(span_m) + " m at " +
                                             std::to_string(c.speed) + " m/s lasts " +
                                             std::to_string(simulated_s) + " s, at most " +
                                             std::to_string(kMaxSimulatedTime_s) + " s allowed");
  }
  if (!(span_m / s.sample_step_m <= kMaxSamples)) {
    throw InputError("simulation.sample_step_m", std::to_string(s.sample_step_m) + " m gives " +
                                                     std::to_string(span_m / s.sample_step_m) +
                                                     " samples over " + std::to_string(span_m) +
                                                     " m, at most " + std::to_string(kMaxSamples) +
                                                     " allowed");
  }
}

/// Parses condition `index`'s own case, so that every condition of a case that parses
/// simulates; its errors name the condition (conditions[i].speed_mps, conditions[i].vehicle.*).
void check_condition(const nlohmann::json& root, std::size_t index, std::size_t entry,
                     const std::string& base_directory) {
  // Errors name the condition's entry in the file (one entry may list several seeds).
  const std::string prefix = "conditions[" + std::to_string(entry) + "]";
  const bool own_vehicle = root.at("conditions").at(entry).contains("vehicle");
  const bool own_irregularities = root.at("conditions").at(entry).contains("irregularities");
  try {
    (void)parse_case(condition_case(root, index, base_directory), "condition", "");
  } catch (const InputError& e) {
    const std::string& field = e.field();
    if (field.rfind(prefix, 0) == 0) throw;
    const std::string track_irregularities = "track.irregularities";
    if (own_irregularities && field.rfind(track_irregularities, 0) == 0) {
      // The condition's own irregularities, which its case carries in the track.
      const std::string what = std::string(e.what()).substr(field.size() + 2);
      throw InputError(prefix + ".irregularities" + field.substr(track_irregularities.size()),
                       what);
    }
    const bool in_vehicle = field == "vehicle" || field.rfind("vehicle.", 0) == 0;
    if (in_vehicle && !own_vehicle) throw;  // the case's own vehicle, shared by the conditions
    const std::string what = std::string(e.what()).substr(field.size() + 2);
    throw InputError(prefix + "." + field, what);
  }
}

}  // namespace

Case parse_case(const nlohmann::json& root, const std::string& default_name,
                const std::string& base_directory) {
  JsonReader r(root, "");
  Case c;
  c.name = r.string_or("name", default_name);
  c.description = r.string_or("description", "");
  if (r.has("conditions")) c.conditions = parse_conditions(r.value("conditions"));
  // With conditions the top-level speed is that of the geometric criteria (`tcopt curve`),
  // by default the fastest train's: the criteria limits are written for line speed.
  if (c.conditions.empty() || r.has("speed_mps")) {
    c.speed = r.number("speed_mps");
  } else {
    for (const OperatingCondition& k : c.conditions) c.speed = std::max(c.speed, k.speed);
  }
  require_positive("speed_mps", c.speed);
  c.gravity = r.number_or("gravity_mps2", track::kStandardGravity);
  require_positive("gravity_mps2", c.gravity);
  JsonReader route = r.object("route");
  c.route = parse_route(route);
  if (r.has("criteria_limits")) c.criteria_limits = parse_limits(r.object("criteria_limits"));
  // The optimiser's section (coordinator::parse_optimisation_section reads it): a case that
  // carries one still simulates as it is.
  if (r.has("optimisation")) (void)r.value("optimisation");
  c.vehicle = vehicle::vehicle_from_case(r.has("vehicle") ? r.value("vehicle") : nlohmann::json(),
                                         base_directory);
  c.track = vehicle::track_from_case(r.has("track") ? r.value("track") : nlohmann::json(),
                                     base_directory);
  c.simulation = sim::parse_simulation_settings(
      r.has("simulation") ? r.value("simulation") : nlohmann::json::object(), "simulation");
  if (r.has("synthetic")) c.synthetic = synthetic::parse_synthetic(r.object("synthetic"));
  r.finish();
  const track::Route check(c.route);  // semantic validation with the same field names
  check_run_extent(c, check.length());
  if (c.track.irregularities) {
    // Measured samples must lie on the route, and a realisation within 50 mm (built here, once
    // per process, so that the evaluations find it made).
    track::check_within_route(*c.track.irregularities, check.length(), "track.irregularities");
    (void)track::shared_irregularities(*c.track.irregularities, check.length());
  }
  if (c.synthetic && !c.synthetic->target.empty()) {
    for (const track::SectionSpec& s : c.route.sections) {
      if (s.kind != track::SectionKind::kTransition ||
          s.shape.family != track::ShapeFamily::kPolynomial) {
        continue;
      }
      const std::size_t n = s.shape.polynomial.coefficients.size();
      if (c.synthetic->target.size() != n) {
        throw InputError("synthetic.target",
                         "expected " + std::to_string(n) +
                             " values (one per term of the case's polynomial), got " +
                             std::to_string(c.synthetic->target.size()));
      }
      break;
    }
  }
  for (std::size_t i = 0; i < c.conditions.size(); ++i) {
    check_condition(root, i, c.conditions[i].entry, base_directory);
  }
  return c;
}

Case load_case(const std::string& path) {
  // The one reader: the case with its parameter files' content in place, as jobs carry it.
  return parse_case(read_self_contained_case(path), std::filesystem::path(path).stem().string());
}

}  // namespace tcopt::cases
