#pragma once

#include <string>

namespace tcopt::sim {

/// Largest wall_clock_limit_s: one day.
inline constexpr double kMaxWallClockLimit_s = 86400.0;

/// Settings of the stiff integrator (CVODE BDF with Newton iteration and a dense direct
/// linear solver). Plain values with defaults that suit the vehicle-track model at the
/// seed's speed; validate() names the first bad field.
struct IntegratorOptions {
  /// Relative local error tolerance (dimensionless). Must be in (0, 0.1].
  double relative_tolerance = 1e-6;
  /// Absolute local error tolerance in the state's own units (m, rad, m/s, rad/s).
  /// Must be positive.
  double absolute_tolerance = 1e-9;
  /// Largest internal step in s; 0 lets CVODE choose. Must be non-negative.
  double max_step_s = 0.0;
  /// Largest number of internal steps over the whole run; reaching it ends the run with
  /// status solver_failed. Must be at least 1.
  long long max_steps = 2'000'000;
  /// Wall-clock budget of one run in s; reaching it ends the run with status timeout.
  /// Must be in (0, kMaxWallClockLimit_s].
  double wall_clock_limit_s = 60.0;
  /// Smallest internal step in s. A step that must shrink below it (the right-hand side
  /// keeps failing, or Newton's iteration keeps diverging) ends the run with status
  /// solver_failed at once instead of creeping on with ever smaller steps until max_steps.
  /// Far below any time scale of the vehicle-track model. Must be in [0, 1e-3].
  double min_step_s = 1e-12;
  /// Highest order of the BDF method, CVODE's full range by default. Must be in [1, 5].
  /// The vehicle-track simulation sets 3 (SimulationSettings, the reason there).
  int max_order = 5;
  /// CVODE's BDF stability-limit detection (CVodeSetStabLimDet): lowers the order when the
  /// step is held back by the stability of orders 3-5 rather than by accuracy.
  bool stability_limit_detection = false;
  /// Steps after which CVODE evaluates the Jacobian again even when Newton's iteration still
  /// converges with the old one (CVodeSetJacEvalFrequency; CVODE's default 51). Must be in
  /// [1, 1e6].
  long long jacobian_max_age_steps = 51;
  /// Steps after which CVODE forms and factors the Newton matrix again with the Jacobian it
  /// has (CVodeSetLSetupFrequency; CVODE's default 20). Must be in [1, 1e6].
  long long linear_setup_max_age_steps = 20;

  /// Throws InputError naming the field (prefixed by `path`, e.g. "case.solver"), its value
  /// and the allowed range.
  void validate(const std::string& path = "solver") const;
};

}  // namespace tcopt::sim
