#include "optimise/optimiser_settings.h"

#include <array>
#include <cmath>
#include <utility>

#include "common/util/input_error.h"

namespace tcopt::coordinator {
namespace {

constexpr std::array<std::pair<Algorithm, std::string_view>, 11> kNames{{
    {Algorithm::kPowell, "powell"},
    {Algorithm::kBobyqa, "bobyqa"},
    {Algorithm::kCobyla, "cobyla"},
    {Algorithm::kSbplx, "sbplx"},
    {Algorithm::kPso, "pso"},
    {Algorithm::kGaco, "gaco"},
    {Algorithm::kHybrid, "hybrid"},
    {Algorithm::kMultiStartPowell, "multistart_powell"},
    {Algorithm::kNsga2, "nsga2"},
    {Algorithm::kParallelPowell, "parallel_powell"},
    {Algorithm::kAsyncDe, "async_de"},
}};

void require_integer_at_least(const std::string& field, long long value, long long minimum) {
  if (value < minimum) {
    throw InputError(field,
                     "must be >= " + std::to_string(minimum) + ", got " + std::to_string(value));
  }
}

}  // namespace

std::string_view to_string(Algorithm algorithm) {
  for (const auto& [a, name] : kNames) {
    if (a == algorithm) return name;
  }
  return "unknown";
}

std::optional<Algorithm> algorithm_from_string(std::string_view name) {
  for (const auto& [a, n] : kNames) {
    if (n == name) return a;
  }
  return std::nullopt;
}

std::string algorithm_names() {
  std::string out;
  for (const auto& [a, name] : kNames) {
    if (!out.empty()) out += ", ";
    out += name;
  }
  return out;
}

bool is_local(Algorithm algorithm) {
  return algorithm == Algorithm::kPowell || algorithm == Algorithm::kBobyqa ||
         algorithm == Algorithm::kCobyla || algorithm == Algorithm::kSbplx;
}

double PenaltySchedule::weight(int outer_iteration) const {
  return initial_weight * std::pow(growth_factor, outer_iteration);
}

void PenaltySchedule::validate(const std::string& prefix) const {
  require_positive(prefix + ".initial_weight", initial_weight);
  require_finite(prefix + ".growth_factor", growth_factor);
  if (!(growth_factor > 1.0)) {
    throw InputError(prefix + ".growth_factor",
                     "must be > 1 so the penalty grows, got " + std::to_string(growth_factor));
  }
  require_integer_at_least(prefix + ".max_outer_iterations", max_outer_iterations, 1);
  if (!std::isfinite(final_weight())) {
    throw InputError(prefix + ".max_outer_iterations",
                     "initial_weight * growth_factor^(max_outer_iterations - 1) overflows; got " +
                         std::to_string(max_outer_iterations) + " outer iterations");
  }
  require_finite(prefix + ".feasibility_tolerance", feasibility_tolerance);
  if (!(feasibility_tolerance >= 0.0 && feasibility_tolerance < 1.0)) {
    throw InputError(prefix + ".feasibility_tolerance",
                     "must be in [0, 1), got " + std::to_string(feasibility_tolerance));
  }
}

void OptimiserSettings::validate(const std::string& prefix) const {
  const std::string& p = prefix;
  if (to_string(algorithm) == "unknown") {
    throw InputError(p + ".algorithm", "is not one of " + algorithm_names());
  }
  require_integer_at_least(p + ".max_evaluations", max_evaluations, 1);
  require_finite(p + ".x_tolerance", x_tolerance);
  if (!(x_tolerance > 0.0 && x_tolerance < 1.0)) {
    throw InputError(p + ".x_tolerance", "must be in (0, 1), got " + std::to_string(x_tolerance));
  }
  require_finite(p + ".f_tolerance", f_tolerance);
  if (!(f_tolerance >= 0.0 && f_tolerance < 1.0)) {
    throw InputError(p + ".f_tolerance", "must be in [0, 1), got " + std::to_string(f_tolerance));
  }
  require_in_range(p + ".initial_step", initial_step, 0.0, 1.0);
  if (!(initial_step > 0.0)) {
    throw InputError(p + ".initial_step", "must be in (0, 1], got " + std::to_string(initial_step));
  }
  penalty.validate(p + ".penalty");

  const bool population = algorithm == Algorithm::kPso || algorithm == Algorithm::kGaco ||
                          algorithm == Algorithm::kHybrid || algorithm == Algorithm::kNsga2;
  if (population) {
    require_integer_at_least(p + ".population_size", population_size, 2);
    require_integer_at_least(p + ".generations", generations, 1);
    if (algorithm == Algorithm::kNsga2 && (population_size < 8 || population_size % 4 != 0)) {
      throw InputError(p + ".population_size", "NSGA-II needs a multiple of 4 of at least 8, got " +
                                                   std::to_string(population_size));
    }
    const long long needed = static_cast<long long>(population_size) * (generations + 1LL) +
                             (algorithm == Algorithm::kHybrid ? 2 : 0);
    if (needed > max_evaluations) {
      throw InputError(p + ".max_evaluations",
                       "must be >= population_size * (generations + 1)" +
                           std::string(algorithm == Algorithm::kHybrid ? " + 2 (polish)" : "") +
                           " = " + std::to_string(needed) + ", got " +
                           std::to_string(max_evaluations));
    }
  }
  if (parallel_points < 0 || parallel_points > 4096) {
    throw InputError(
        p + ".parallel_points",
        "must be in [0, 4096] (0: parallel_powell max(2, the service's workers), async_de the "
        "service's workers), got " +
            std::to_string(parallel_points));
  }
  require_in_range(p + ".bound_margin", bound_margin, 0.0, 1000.0);
  if (max_restarts < 0 || max_restarts > 100) {
    throw InputError(p + ".max_restarts",
                     "must be in [0, 100], got " + std::to_string(max_restarts));
  }
  require_in_range(p + ".restart_tolerance", restart_tolerance, 0.0, 1.0);
  if (!(restart_tolerance < 1.0)) {
    throw InputError(p + ".restart_tolerance",
                     "must be in [0, 1), got " + std::to_string(restart_tolerance));
  }
  if (global_samples < 0 || global_samples > 4096) {
    throw InputError(p + ".global_samples",
                     "must be in [0, 4096], got " + std::to_string(global_samples));
  }
  if (global_starts < 1 || global_starts > 100) {
    throw InputError(p + ".global_starts",
                     "must be in [1, 100], got " + std::to_string(global_starts));
  }
  if (population_bound_margin) {
    require_in_range(p + ".population_bound_margin", *population_bound_margin, 0.0, 1000.0);
  }
  if (algorithm == Algorithm::kAsyncDe) {
    require_integer_at_least(p + ".population_size", population_size, 5);
    if (max_evaluations < population_size) {
      throw InputError(p + ".max_evaluations",
                       "must be >= population_size = " + std::to_string(population_size) +
                           ", got " + std::to_string(max_evaluations));
    }
  }
  if (algorithm == Algorithm::kMultiStartPowell) {
    require_integer_at_least(p + ".starts", starts, 2);
    if (max_evaluations / starts < 2) {
      throw InputError(p + ".max_evaluations", "must give each of the " + std::to_string(starts) +
                                                   " starts at least 2 evaluations, got " +
                                                   std::to_string(max_evaluations));
    }
  }
}

}  // namespace tcopt::coordinator
