#pragma once

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "common/contact/fastsim.h"
#include "common/sim/integrator_options.h"

namespace tcopt::sim {

/// When a run counts as derailed (docs/model.md Sec. 6).
struct DerailmentLimits {
  /// Limit of a wheel's Y/Q, averaged over `nadal_window_m`. Default: Nadal's formula
  /// (tan γ − μ)/(1 + μ tan γ) for the S1002 flank angle γ = 70° and μ = 0.35 (= 1.22),
  /// rounded down. Must be in (0, 5].
  double nadal_limit = 1.2;
  /// Length of the sliding window of the Y/Q mean, m (2 m as in EN 14363's Y/Q assessment).
  /// Must be in (0, 50].
  double nadal_window_m = 2.0;
  /// A wheel without load for longer than this distance has lifted off, m. Must be in (0, 50].
  double lift_off_distance_m = 1.0;
  /// Largest |lateral displacement of a wheelset relative to its rails|, m; beyond it the
  /// flange has climbed the rail. Must be in (0, 0.03] (the contact geometry's range).
  double lateral_limit_m = 0.025;

  void validate(const std::string& path) const;
};

/// Settings of one simulation that are neither route nor vehicle: solver, sampling,
/// quality-function window, derailment and penalty. Plain values with defaults.
struct SimulationSettings {
  /// Integrator tolerances and limits. The absolute tolerance decides how reproducible the
  /// QFs are: with 1e-6 (m, rad, m/s) a last-bit change of the right-hand side moved the seed
  /// route's QF7 by 0.8 % (the car body's small accelerations are integrated from velocities
  /// known only to that tolerance), with 1e-7 by 0.02 % at about the same cost
  /// (docs/model.md Sec. 9).
  /// The BDF order is limited to 3 with CVODE's stability-limit detection: orders 3-5 are
  /// unstable near the imaginary axis, where the wheel/rail contact's lightly damped fast
  /// modes lie, so with orders up to 5 CVODE kept shrinking its step (the seed route 6 234
  /// steps, 4 208 now, the QFs within 0.04 % and less sensitive to last-bit changes); order 2
  /// alone (A-stable) was as good on smooth runs but took 2.3 times the steps on a rough curve
  /// whose wheelsets oscillate (docs/model.md Sec. 9, "Order of the method").
  /// The Jacobian is kept for up to 200 steps and the Newton matrix for up to 40 (CVODE's
  /// defaults 51 and 20) as long as Newton's iteration converges with them: with the defaults
  /// at least three quarters of the seed route's Jacobians were the age limit's, not a failed
  /// convergence's, and a Jacobian costs 36 right-hand sides (docs/model.md Sec. 9).
  IntegratorOptions solver{.relative_tolerance = 1e-5,
                           .absolute_tolerance = 1e-7,
                           .max_step_s = 0.0,
                           .max_steps = 2'000'000,
                           .wall_clock_limit_s = 60.0,
                           .max_order = 3,
                           .stability_limit_detection = true,
                           .jacobian_max_age_steps = 200,
                           .linear_setup_max_age_steps = 40};
  /// Distance between rows of the history, m. Must be a positive multiple of sample_step_m
  /// (within rounding).
  double output_step_m = 0.5;
  /// Distance between the samples of the derailment checks and the run's extremes, m. The
  /// QFs do not depend on it: they are integrated over the integrator's own steps
  /// (QualityFunctionIntegrals). Must be in [1e-3, 1].
  double sample_step_m = 0.05;
  /// Car-body arc length where the run starts and ends, m; end defaults to the route's
  /// length.
  double start_m = 0.0;
  std::optional<double> end_m;
  /// QF window [begin, end] in car-body arc length, m; defaults to the whole run.
  std::optional<double> qf_window_begin_m;
  std::optional<double> qf_window_end_m;
  /// Value every QF gets when the run does not reach its end (derailed, solver failure,
  /// timeout). Must be positive and finite.
  double qf_penalty = 1.0e6;
  DerailmentLimits derailment;
  /// Lateral displacement added to both wheelsets and the car body after the static
  /// equilibrium, m (a disturbance for stability studies). Must be in [-0.01, 0.01].
  double initial_lateral_offset_m = 0.0;
  /// FASTSIM grid.
  contact::FastsimOptions fastsim;

  /// Throws InputError naming the field (under `path`).
  void validate(const std::string& path = "simulation") const;
};

/// Reads the "simulation" object of a case (every key optional; unknown keys rejected).
/// Keys: relative_tolerance, absolute_tolerance, max_step_s, max_steps, wall_clock_limit_s,
/// max_order, stability_limit_detection, jacobian_max_age_steps, linear_setup_max_age_steps,
/// output_step_m, sample_step_m, start_m, end_m, qf_window_begin_m, qf_window_end_m,
/// qf_penalty, initial_lateral_offset_m, nadal_limit, nadal_window_m, lift_off_distance_m,
/// lateral_limit_m, fastsim_strips, fastsim_elements_per_strip.
SimulationSettings parse_simulation_settings(const nlohmann::json& json,
                                             const std::string& path = "simulation");

}  // namespace tcopt::sim
