#include "common/sim/integrator_options.h"

#include <cmath>
#include <string>
#include <utility>

#include "common/util/input_error.h"

namespace tcopt::sim {

void IntegratorOptions::validate(const std::string& path) const {
  const auto name = [&](const char* field) { return path.empty() ? field : path + "." + field; };
  require_in_range(name("relative_tolerance"), relative_tolerance, 1e-14, 0.1);
  require_positive(name("absolute_tolerance"), absolute_tolerance);
  require_non_negative(name("max_step_s"), max_step_s);
  if (max_steps < 1) {
    throw InputError(name("max_steps"),
                     "is " + std::to_string(max_steps) + "; it must be at least 1");
  }
  require_positive(name("wall_clock_limit_s"), wall_clock_limit_s);
  // Beyond a day the limit is no limit (and 1e10 s overflows the clock's count).
  require_in_range(name("wall_clock_limit_s"), wall_clock_limit_s, 0.0, kMaxWallClockLimit_s);
  require_in_range(name("min_step_s"), min_step_s, 0.0, 1e-3);
  if (max_order < 1 || max_order > 5) {
    throw InputError(name("max_order"),
                     "is " + std::to_string(max_order) + "; it must be in [1, 5]");
  }
  for (const auto& [field, steps] :
       {std::pair{"jacobian_max_age_steps", jacobian_max_age_steps},
        std::pair{"linear_setup_max_age_steps", linear_setup_max_age_steps}}) {
    if (steps < 1 || steps > 1'000'000) {
      throw InputError(name(field), "is " + std::to_string(steps) + "; it must be in [1, 1000000]");
    }
  }
}

}  // namespace tcopt::sim
