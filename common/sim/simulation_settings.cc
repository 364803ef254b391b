#include "common/sim/simulation_settings.h"

#include <cmath>

#include "common/util/input_error.h"
#include "common/util/json_reader.h"

namespace tcopt::sim {
namespace {
std::string join(const std::string& path, const char* field) {
  return path.empty() ? std::string(field) : path + "." + field;
}
}  // namespace

void DerailmentLimits::validate(const std::string& path) const {
  require_positive(join(path, "nadal_limit"), nadal_limit);
  require_in_range(join(path, "nadal_limit"), nadal_limit, 0.0, 5.0);
  require_positive(join(path, "nadal_window_m"), nadal_window_m);
  require_in_range(join(path, "nadal_window_m"), nadal_window_m, 0.0, 50.0);
  require_positive(join(path, "lift_off_distance_m"), lift_off_distance_m);
  require_in_range(join(path, "lift_off_distance_m"), lift_off_distance_m, 0.0, 50.0);
  require_positive(join(path, "lateral_limit_m"), lateral_limit_m);
  require_in_range(join(path, "lateral_limit_m"), lateral_limit_m, 0.0, 0.03);
}

void SimulationSettings::validate(const std::string& path) const {
  solver.validate(path);
  require_in_range(join(path, "sample_step_m"), sample_step_m, 1e-3, 1.0);
  require_positive(join(path, "output_step_m"), output_step_m);
  const double ratio = output_step_m / sample_step_m;
  if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio || ratio < 0.5) {
    throw InputError(join(path, "output_step_m"), "must be a whole multiple of sample_step_m (" +
                                                      std::to_string(sample_step_m) + " m), got " +
                                                      std::to_string(output_step_m));
  }
  require_finite(join(path, "start_m"), start_m);
  if (end_m) {
    require_finite(join(path, "end_m"), *end_m);
    if (!(*end_m > start_m + sample_step_m)) {
      throw InputError(join(path, "end_m"), "must exceed start_m by more than sample_step_m, got " +
                                                std::to_string(*end_m));
    }
  }
  if (qf_window_begin_m) require_finite(join(path, "qf_window_begin_m"), *qf_window_begin_m);
  if (qf_window_end_m) require_finite(join(path, "qf_window_end_m"), *qf_window_end_m);
  if (qf_window_begin_m && qf_window_end_m && !(*qf_window_end_m > *qf_window_begin_m)) {
    throw InputError(join(path, "qf_window_end_m"),
                     "must exceed qf_window_begin_m, got " + std::to_string(*qf_window_end_m));
  }
  require_positive(join(path, "qf_penalty"), qf_penalty);
  require_in_range(join(path, "initial_lateral_offset_m"), initial_lateral_offset_m, -0.01, 0.01);
  derailment.validate(path);
  fastsim.validate();
}

SimulationSettings parse_simulation_settings(const nlohmann::json& json, const std::string& path) {
  JsonReader r(json, path);
  SimulationSettings s;
  s.solver.relative_tolerance = r.number_or("relative_tolerance", s.solver.relative_tolerance);
  s.solver.absolute_tolerance = r.number_or("absolute_tolerance", s.solver.absolute_tolerance);
  s.solver.max_step_s = r.number_or("max_step_s", s.solver.max_step_s);
  s.solver.max_steps = r.integer_or("max_steps", s.solver.max_steps);
  s.solver.wall_clock_limit_s = r.number_or("wall_clock_limit_s", s.solver.wall_clock_limit_s);
  const long long max_order = r.integer_or("max_order", s.solver.max_order);
  if (max_order < 1 || max_order > 5) {  // before the narrowing to int
    throw InputError(join(path, "max_order"),
                     "is " + std::to_string(max_order) + "; it must be in [1, 5]");
  }
  s.solver.max_order = static_cast<int>(max_order);
  s.solver.stability_limit_detection =
      r.boolean_or("stability_limit_detection", s.solver.stability_limit_detection);
  s.solver.jacobian_max_age_steps =
      r.integer_or("jacobian_max_age_steps", s.solver.jacobian_max_age_steps);
  s.solver.linear_setup_max_age_steps =
      r.integer_or("linear_setup_max_age_steps", s.solver.linear_setup_max_age_steps);
  s.output_step_m = r.number_or("output_step_m", s.output_step_m);
  s.sample_step_m = r.number_or("sample_step_m", s.sample_step_m);
  s.start_m = r.number_or("start_m", s.start_m);
  s.end_m = r.optional_number("end_m");
  s.qf_window_begin_m = r.optional_number("qf_window_begin_m");
  s.qf_window_end_m = r.optional_number("qf_window_end_m");
  s.qf_penalty = r.number_or("qf_penalty", s.qf_penalty);
  s.initial_lateral_offset_m = r.number_or("initial_lateral_offset_m", s.initial_lateral_offset_m);
  s.derailment.nadal_limit = r.number_or("nadal_limit", s.derailment.nadal_limit);
  s.derailment.nadal_window_m = r.number_or("nadal_window_m", s.derailment.nadal_window_m);
  s.derailment.lift_off_distance_m =
      r.number_or("lift_off_distance_m", s.derailment.lift_off_distance_m);
  s.derailment.lateral_limit_m = r.number_or("lateral_limit_m", s.derailment.lateral_limit_m);
  const auto grid = [&](const char* key, int fallback) {
    const long long n = r.integer_or(key, fallback);
    if (n < 1 || n > 1000) {
      throw InputError(join(path, key), "must be in [1, 1000], got " + std::to_string(n));
    }
    return static_cast<int>(n);
  };
  s.fastsim.strips = grid("fastsim_strips", s.fastsim.strips);
  s.fastsim.elements_per_strip = grid("fastsim_elements_per_strip", s.fastsim.elements_per_strip);
  r.finish();
  s.validate(path);
  return s;
}

}  // namespace tcopt::sim
