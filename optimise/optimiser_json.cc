#include "optimise/optimiser_json.h"

#include <cmath>
#include <limits>

#include "common/util/csv_writer.h"
#include "common/util/input_error.h"

namespace tcopt::coordinator {
namespace {

/// An integer setting within [lo, hi] (before the narrowing to the struct's type).
long long bounded_integer(JsonReader& reader, std::string_view key, long long fallback,
                          long long lo, long long hi) {
  const long long v = reader.integer_or(key, fallback);
  if (v < lo || v > hi) {
    throw InputError(reader.field(key), "must be an integer in [" + std::to_string(lo) + ", " +
                                            std::to_string(hi) + "], got " + std::to_string(v));
  }
  return v;
}

}  // namespace

OptimiserSettings parse_optimiser_settings(JsonReader& r, const std::string& path) {
  OptimiserSettings s;
  if (r.has("algorithm")) {
    const std::string name = r.string("algorithm");
    const auto algorithm = algorithm_from_string(name);
    if (!algorithm) {
      throw InputError(r.field("algorithm"), "'" + name + "' is not one of " + algorithm_names());
    }
    s.algorithm = *algorithm;
  }
  constexpr long long kMaxCount = 1'000'000'000;
  s.max_evaluations =
      static_cast<int>(bounded_integer(r, "max_evaluations", s.max_evaluations, 1, kMaxCount));
  s.x_tolerance = r.number_or("x_tolerance", s.x_tolerance);
  s.f_tolerance = r.number_or("f_tolerance", s.f_tolerance);
  s.initial_step = r.number_or("initial_step", s.initial_step);
  s.population_size =
      static_cast<int>(bounded_integer(r, "population_size", s.population_size, 2, kMaxCount));
  s.generations = static_cast<int>(bounded_integer(r, "generations", s.generations, 1, kMaxCount));
  s.seed = static_cast<unsigned>(
      bounded_integer(r, "seed", s.seed, 0, std::numeric_limits<unsigned>::max()));
  s.starts = static_cast<int>(bounded_integer(r, "starts", s.starts, 2, 10'000));
  s.parallel_points =
      static_cast<int>(bounded_integer(r, "parallel_points", s.parallel_points, 0, 4096));
  s.bounded_evaluations = r.boolean_or("bounded_evaluations", s.bounded_evaluations);
  s.bound_margin = r.number_or("bound_margin", s.bound_margin);
  s.population_bound_margin = r.optional_number("population_bound_margin");
  s.max_restarts = static_cast<int>(bounded_integer(r, "max_restarts", s.max_restarts, 0, 100));
  s.restart_tolerance = r.number_or("restart_tolerance", s.restart_tolerance);
  s.global_samples =
      static_cast<int>(bounded_integer(r, "global_samples", s.global_samples, 0, 4096));
  s.global_starts = static_cast<int>(bounded_integer(r, "global_starts", s.global_starts, 1, 100));
  if (r.has("penalty")) {
    JsonReader p = r.object("penalty");
    s.penalty.initial_weight = p.number_or("initial_weight", s.penalty.initial_weight);
    s.penalty.growth_factor = p.number_or("growth_factor", s.penalty.growth_factor);
    s.penalty.max_outer_iterations = static_cast<int>(
        bounded_integer(p, "max_outer_iterations", s.penalty.max_outer_iterations, 1, 1000));
    s.penalty.feasibility_tolerance =
        p.number_or("feasibility_tolerance", s.penalty.feasibility_tolerance);
    p.finish();
  }
  r.finish();
  s.validate(path);
  return s;
}

Objective parse_objective(const nlohmann::json& value, const std::string& path) {
  Objective objective;
  if (value.is_string()) {
    objective = single_value_objective(value.get<std::string>());
  } else if (value.is_object()) {
    JsonReader r(value, path);
    const nlohmann::json& terms = r.value("terms");
    if (!terms.is_array()) {
      throw InputError(r.field("terms"), std::string("must be an array, got ") + terms.type_name());
    }
    for (std::size_t i = 0; i < terms.size(); ++i) {
      const std::string field = r.field("terms") + "[" + std::to_string(i) + "]";
      if (!terms[i].is_object())
        throw InputError(field, "must be an object {\"value\": ..., \"weight\": ...}");
      JsonReader t(terms[i], field);
      objective.terms.push_back({t.string("value"), t.number_or("weight", 1.0)});
      t.finish();
    }
    objective.failure_value = r.number_or("failure_value", objective.failure_value);
    r.finish();
  } else {
    throw InputError(path, std::string("must be a value name such as \"QF7\" or an object with "
                                       "\"terms\", got ") +
                               value.type_name());
  }
  objective.validate(path);
  return objective;
}

std::vector<ValueLimit> parse_value_limits(const nlohmann::json& value, const std::string& path) {
  if (!value.is_array())
    throw InputError(path, std::string("must be an array, got ") + value.type_name());
  std::vector<ValueLimit> limits;
  for (std::size_t i = 0; i < value.size(); ++i) {
    const std::string field = path + "[" + std::to_string(i) + "]";
    if (!value[i].is_object())
      throw InputError(field, "must be an object {\"value\": ..., \"upper\": ...}");
    JsonReader r(value[i], field);
    ValueLimit limit;
    limit.value_name = r.string("value");
    limit.lower = r.number_or("lower", limit.lower);
    limit.upper = r.number_or("upper", limit.upper);
    limit.scale = r.number_or("scale", limit.scale);
    r.finish();
    if (limit.value_name.empty()) throw InputError(field + ".value", "must not be empty");
    if (std::isinf(limit.lower) && std::isinf(limit.upper)) {
      throw InputError(field, "needs \"lower\", \"upper\" or both");
    }
    if (!(limit.lower <= limit.upper)) {
      throw InputError(field + ".upper", "must be >= lower");
    }
    require_positive(field + ".scale", limit.scale);
    limits.push_back(limit);
  }
  return limits;
}

std::optional<AggregateRule> parse_condition_aggregate(JsonReader& r) {
  if (!r.has("aggregate") && !r.has("aggregate_level")) return std::nullopt;
  AggregateRule rule;
  if (r.has("aggregate")) {
    const std::string name = r.string("aggregate");
    const auto kind = condition_aggregate_from_name(name);
    if (!kind) {
      throw InputError(
          r.field("aggregate"),
          "must be \"weighted_sum\", \"max\", \"quantile\" or \"cvar\", got '" + name + "'");
    }
    rule.kind = *kind;
  }
  const std::string kind_name(to_string(rule.kind));
  if (!has_level(rule.kind)) {
    if (r.has("aggregate_level")) {
      throw InputError(r.field("aggregate_level"),
                       "is for \"aggregate\": \"quantile\" or \"cvar\" only, not " + kind_name +
                           (r.has("aggregate") ? "" : " (the default)"));
    }
    return rule;
  }
  if (!r.has("aggregate_level")) {
    throw InputError(r.field("aggregate_level"),
                     "is required for \"" + kind_name + "\": a number in (0, 1), e.g. 0.9");
  }
  rule.level = r.number("aggregate_level");
  // At 0 the cvar is the weighted sum and the quantile the best-served condition, at 1 both
  // are the max: weighted_sum and max say so by name, and the minimum is no robust objective.
  if (!(rule.level > 0.0 && rule.level < 1.0)) {
    throw InputError(r.field("aggregate_level"), "must be in (0, 1) (both ends excluded) for \"" +
                                                     kind_name + "\", got " +
                                                     format_number(rule.level));
  }
  return rule;
}

OptimisationSpec parse_optimisation_section(JsonReader& r) {
  OptimisationSpec spec;
  if (r.has("optimiser")) {
    JsonReader o = r.object("optimiser");
    spec.settings = parse_optimiser_settings(o, r.field("optimiser"));
  }
  const bool pareto = spec.settings.algorithm == Algorithm::kNsga2;
  if (r.has("objective") && r.has("objectives")) {
    throw InputError(r.field("objectives"),
                     "give either \"objective\" or \"objectives\", not both");
  }
  if (pareto && r.has("objective")) {
    throw InputError(r.field("objective"), "nsga2 needs \"objectives\": an array of two");
  }
  if (!pareto && r.has("objectives")) {
    throw InputError(r.field("objectives"),
                     "is for the Pareto mode (algorithm nsga2); give one \"objective\"");
  }
  if (pareto) {
    if (!r.has("objectives")) {
      throw InputError(r.field("objectives"), "the Pareto mode (nsga2) needs two objectives");
    }
    const nlohmann::json& list = r.value("objectives");
    if (!list.is_array() || list.size() != 2) {
      throw InputError(r.field("objectives"), "must be an array of two objectives for nsga2");
    }
    for (std::size_t k = 0; k < 2; ++k) {
      spec.objectives.push_back(
          parse_objective(list[k], r.field("objectives") + "[" + std::to_string(k) + "]"));
    }
  } else {
    if (!r.has("objective")) {
      throw InputError(r.field("objective"),
                       "is required (one objective; \"objectives\" is for nsga2)");
    }
    spec.objectives.push_back(parse_objective(r.value("objective"), r.field("objective")));
  }
  if (r.has("constraints")) {
    spec.value_limits = parse_value_limits(r.value("constraints"), r.field("constraints"));
  }
  if (r.has("end_angle_as_clothoid")) {
    const double tolerance = r.number("end_angle_as_clothoid");
    require_non_negative(r.field("end_angle_as_clothoid"), tolerance);
    spec.end_angle_tolerance = tolerance;
  }
  if (r.has("y_end_m")) {
    JsonReader y = r.object("y_end_m");
    OptimisationSpec::EndOffsetLimit limit;
    limit.lower_m = y.number_or("lower", limit.lower_m);
    limit.upper_m = y.number_or("upper", limit.upper_m);
    limit.scale_m = y.number_or("scale", limit.scale_m);
    y.finish();
    if (std::isinf(limit.lower_m) && std::isinf(limit.upper_m)) {
      throw InputError(r.field("y_end_m"), "needs \"lower\", \"upper\" or both (m)");
    }
    if (!(limit.lower_m <= limit.upper_m)) {
      throw InputError(y.field("upper"), "must be >= lower (" + format_number(limit.lower_m) +
                                             " m), got " + format_number(limit.upper_m));
    }
    require_positive(y.field("scale"), limit.scale_m);
    spec.end_offset = limit;
  }
  if (r.has("same_alignment")) {
    JsonReader a = r.object("same_alignment");
    const auto si = [](std::optional<double> milli) -> std::optional<double> {
      if (milli) return *milli * 1e-3;
      return std::nullopt;
    };
    SameAlignmentTolerances tolerances;
    tolerances.end_angle_rad = si(a.optional_number("end_angle_mrad"));
    tolerances.shift_m = si(a.optional_number("shift_mm"));
    tolerances.centre_station_m = si(a.optional_number("centre_station_mm"));
    a.finish();
    validate(tolerances, r.field("same_alignment"));
    spec.same_alignment = tolerances;
  }
  if (r.has("design_limits")) {
    spec.design_limits =
        parse_design_limit_hold(r.value("design_limits"), r.field("design_limits"));
  }
  if (r.has("coefficient_sharing")) {
    const std::string sharing = r.string("coefficient_sharing");
    if (sharing == "shared") {
      spec.sharing = CoefficientSharing::kShared;
    } else if (sharing == "separate") {
      spec.sharing = CoefficientSharing::kSeparate;
    } else {
      throw InputError(r.field("coefficient_sharing"),
                       "must be \"shared\" or \"separate\", got '" + sharing + "'");
    }
  }
  spec.aggregate = parse_condition_aggregate(r);
  r.finish();
  return spec;
}

}  // namespace tcopt::coordinator
