#pragma once

#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "common/contact/wheel_rail_geometry.h"
#include "common/sim/integrator.h"
#include "common/sim/quality_functions.h"
#include "common/sim/run_status.h"
#include "common/sim/simulation_settings.h"
#include "common/vehicle/route_geometry.h"
#include "common/vehicle/track_parameters.h"
#include "common/vehicle/vehicle_topology.h"
#include "common/vehicle/vehicle_track_model.h"

namespace tcopt::sim {

/// A bounded evaluation (docs/optimiser.md, "Bounded evaluations"): the run stops as soon as
/// QF number `qf_index` + 1 can no longer end at or below `above`. Every QF integrand is
/// non-negative, so the integral so far over the window's whole length is a lower bound of
/// the final QF; the stop depends on the run and the bound alone, so it is reproducible.
struct QfBound {
  int qf_index = 6;    ///< 0..kQualityFunctionCount-1 (6: QF7)
  double above = 0.0;  ///< finite
};

/// Everything one simulation needs. References must outlive the call.
struct RunInputs {
  const vehicle::RouteGeometry& route;
  double route_length_m;  ///< the run ends there unless settings.end_m says otherwise
  double speed_mps;       ///< constant speed of travel, >= 0.5
  const vehicle::VehicleTopology& vehicle;
  const vehicle::TrackParameters& track;
  const contact::WheelRailGeometry& contact;
  SimulationSettings settings;
  /// Gravitational acceleration g in m/s², > 0 (the case's gravity_mps2).
  double gravity_mps2 = track::kStandardGravity;
  /// When set, the run ends with status bounded once the QF's lower bound exceeds it.
  std::optional<QfBound> stop_above;
  /// The rails' irregularities on this route, or none (docs/model.md "Track irregularities").
  const track::Irregularities* irregularities = nullptr;
};

/// One sample of a run, handed to the history writer every output step.
struct RunSample {
  double s_m = 0.0;  ///< car-body arc length
  double t_s = 0.0;
  std::span<const double> state;       ///< in the order of `layout`
  std::span<const double> derivative;  ///< d(state)/dt at the same instant
  const vehicle::ModelOutputs* outputs = nullptr;
  const vehicle::StateLayout* layout = nullptr;  ///< the vehicle's state layout
};

/// Outcome of one simulation.
struct RunResult {
  RunStatus status = RunStatus::kOk;
  std::string message;  ///< why, when status is not ok
  /// QF1..QF9 (seed Sec. 3.3) over the window, integrated over the integrator's steps
  /// (QualityFunctionIntegrals); every one is settings.qf_penalty when the run did not reach
  /// its end, except a bounded run's: the lower bounds where it stopped.
  std::array<double, kQualityFunctionCount> qf{};
  /// QF7, QF8, QF9 with the bodies' absolute lateral accelerations instead of those relative
  /// to their track frames (AbsoluteLateralAccelerations), m/s²; reported, never an objective.
  /// NaN when the run did not reach its end.
  std::array<double, 3> qf_absolute{};
  IntegratorStatistics statistics;
  double wall_time_s = 0.0;                   ///< whole run, set-up included
  double reached_m = 0.0;                     ///< car-body arc length reached
  double max_y_over_q = 0.0;                  ///< largest instantaneous wheel Y/Q
  double max_relative_lateral_m = 0.0;        ///< largest |wheelset lateral relative to its rails|
  double max_body_specific_force_mps2 = 0.0;  ///< largest |body lateral accelerometer reading|
  long long samples = 0;  ///< samples evaluated for the derailment checks (run_simulation)
  /// How often a contact point started or stopped carrying load between two consecutive
  /// samples, summed over every point of every wheel: a diagnostic of the objective's noise
  /// (bench/objective_noise.cc), not an outcome.
  long long contact_changes = 0;
};

/// The sample after grid point `k` (samples lie on the grid of sample_step_m) when the
/// integrator's last internal step spanned `step_in_grid_steps` grid steps: that many ahead
/// (at least 1), rounded down to a divisor of `per_output` (the grid steps between history
/// rows, >= 1), the sample a multiple of it, so every history row is a sample. Where one
/// internal step spans several grid points the solution there is one interpolating
/// polynomial: sampling it finer adds model evaluations, not information.
long long next_sample(long long k, double step_in_grid_steps, long long per_output);

/// Runs one simulation from the static equilibrium at settings.start_m to the end. Never
/// throws for a physical failure: derailment, solver failure and timeout are statuses.
/// Throws InputError for invalid settings. `on_output` (may be empty) gets a sample every
/// settings.output_step_m, the first at the start. With inputs.stop_above the run ends,
/// status bounded, at the first sample where that QF's lower bound exceeds the bound (a
/// derailment seen at the same sample is reported instead); throws InputError for a bound
/// that is not finite or names no QF.
RunResult run_simulation(const RunInputs& inputs,
                         const std::function<void(const RunSample&)>& on_output = {});

/// What a contact geometry is built from: the wheel and rail profiles ("S1002" and "60E1"
/// built in, anything else read as a profile file) and their set-up. Throws InputError.
struct ContactGeometryInputs {
  contact::Profile wheel;
  contact::Profile rail;
  contact::ContactSetup setup;
};
ContactGeometryInputs contact_geometry_inputs(const vehicle::VehicleTopology& vehicle,
                                              const vehicle::TrackParameters& track);

/// The wheel/rail contact geometry of a vehicle's wheels on a track's rails, built afresh
/// (shared_contact_geometry() in contact_geometry_cache.h reuses one). Throws InputError.
std::unique_ptr<contact::WheelRailGeometry> make_contact_geometry(
    const vehicle::VehicleTopology& vehicle, const vehicle::TrackParameters& track);

/// QF names "QF1".."QF9".
std::string quality_function_name(int index);

}  // namespace tcopt::sim
