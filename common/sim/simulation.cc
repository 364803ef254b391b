#include "common/sim/simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <vector>

#include "common/contact/profile_file.h"
#include "common/contact/rail_60e1_profile.h"
#include "common/contact/s1002_profile.h"
#include "common/sim/absolute_lateral_accelerations.h"
#include "common/sim/equilibrium_cache.h"
#include "common/util/input_error.h"
#include "common/vehicle/state_layout.h"

namespace tcopt::sim {
namespace {

using vehicle::StateLayout;

// Per-wheel derailment watch: sliding mean of Y/Q and distance without load. Distances are
// counted in whole steps of the sample grid: a sample stands for the grid steps since the
// previous one (1 where the samples are dense, more where they skip, run_simulation).
class DerailmentWatch {
 public:
  DerailmentWatch(const StateLayout& layout, const DerailmentLimits& limits, double sample_step_m)
      : layout_(layout),
        limits_(limits),
        window_steps_(std::max<long long>(
            1, static_cast<long long>(std::lround(limits.nadal_window_m / sample_step_m)))),
        sample_step_m_(sample_step_m),
        y_over_q_(2 * layout.wheelset_count()),
        sum_(2 * layout.wheelset_count(), 0.0),
        covered_steps_(2 * layout.wheelset_count(), 0),
        unloaded_steps_(2 * layout.wheelset_count(), 0) {}

  /// Returns a message when the sample, standing for `grid_steps` steps of the sample grid,
  /// shows derailment; empty otherwise.
  std::string check(const vehicle::ModelOutputs& out, long long grid_steps) {
    const double weight = static_cast<double>(grid_steps);
    for (std::size_t i = 0; i < layout_.wheelset_count(); ++i) {
      // Relative to the centre of its rails (their alignment included): the flange's reach.
      const double rel = out.relative_lateral_m[i];
      // Counted 1-based in file order, as the track columns (track<k>_y_m) are.
      const std::string wheelset = "wheelset " + std::to_string(i + 1);
      if (std::abs(rel) > limits_.lateral_limit_m) {
        return wheelset + " lateral displacement " + std::to_string(rel * 1e3) +
               " mm relative to the rails exceeds the limit " +
               std::to_string(limits_.lateral_limit_m * 1e3) + " mm";
      }
      for (std::size_t side = 0; side < 2; ++side) {
        const vehicle::WheelOutput& w = out.wheels[i][side];
        const std::size_t k = 2 * i + side;
        // The window's mean weighs each sample by the grid steps it stands for; with every
        // sample one step it is the plain mean of the last window_steps_ samples.
        auto& history = y_over_q_[k];
        history.push_back({w.y_over_q(), grid_steps});
        sum_[k] += w.y_over_q() * weight;
        covered_steps_[k] += grid_steps;
        while (covered_steps_[k] - history.front().second >= window_steps_) {
          sum_[k] -= history.front().first * static_cast<double>(history.front().second);
          covered_steps_[k] -= history.front().second;
          history.pop_front();
        }
        const char* name = side == 0 ? "left" : "right";
        if (covered_steps_[k] >= window_steps_) {
          const double mean = sum_[k] / static_cast<double>(covered_steps_[k]);
          if (mean > limits_.nadal_limit) {
            return wheelset + " " + name + " wheel: Y/Q over " +
                   std::to_string(limits_.nadal_window_m) + " m is " + std::to_string(mean) +
                   ", above the Nadal limit " + std::to_string(limits_.nadal_limit);
          }
        }
        // Counted in grid steps, each standing for one sample step: a sum of distances would
        // pass the limit one sample early by rounding (20 × 0.05 m sums to just above 1 m).
        unloaded_steps_[k] = w.vertical_force_q_n > 0.0 ? 0 : unloaded_steps_[k] + grid_steps;
        const double unloaded_m = static_cast<double>(unloaded_steps_[k]) * sample_step_m_;
        if (unloaded_m > limits_.lift_off_distance_m) {
          return wheelset + " " + name + " wheel lifted off for " + std::to_string(unloaded_m) +
                 " m";
        }
      }
    }
    return {};
  }

 private:
  const StateLayout& layout_;
  DerailmentLimits limits_;
  long long window_steps_;
  double sample_step_m_;
  // Per wheel, 2·wheelset + side: (Y/Q, grid steps it stands for), oldest first.
  std::vector<std::deque<std::pair<double, long long>>> y_over_q_;
  std::vector<double> sum_;
  std::vector<long long> covered_steps_;
  std::vector<long long> unloaded_steps_;
};

// The vehicle–track model with the contact QFs' integrands as quadrature states behind its
// own (QualityFunctionIntegrals): the BDF integrates them with the model's steps, from the
// same evaluations, and they feed nothing back. The integrator leaves them out of its error
// and convergence tests, so they change neither the steps nor the iterations.
// The quadrature states are carried at 2⁻²⁰⁰ of their value (exact in binary floating
// point): the difference-quotient Jacobian puts their integrands' derivatives into the Newton
// matrix's rows (a normal force's by the penetration is the contact stiffness, ~1e9 N/m), and
// at full scale its partial pivoting could pick those rows for the model's columns. Scaled,
// they never do, and the model's Newton steps are solved as without them.
constexpr double kQuadratureScale = 0x1p-200;

class ModelWithQuadratures final : public OdeSystem {
 public:
  explicit ModelWithQuadratures(const vehicle::VehicleTrackModel& model) : model_(model) {}
  std::size_t size() const override { return model_.size() + kContactQualityFunctions.size(); }
  bool derivatives(double t_s, const double* y, double* ydot) override {
    if (!model_.evaluate(t_s, y, ydot, &outputs_)) return false;
    const std::array<double, 4> f = contact_integrands(outputs_);
    for (std::size_t j = 0; j < f.size(); ++j) ydot[model_.size() + j] = kQuadratureScale * f[j];
    return true;
  }

 private:
  const vehicle::VehicleTrackModel& model_;
  vehicle::ModelOutputs outputs_;
};

}  // namespace

long long next_sample(long long k, double step_in_grid_steps, long long per_output) {
  // The skip is a divisor of per_output and the sample a multiple of it, so samples of runs
  // whose steps differ a little still fall on the same grid points (less noise in the QFs
  // than skipping by the step's exact length: 0.045 % against 0.051 % spread of QF7 over
  // coefficient changes of 1e-9, docs/model.md Sec. 9).
  long long ahead = 1;  // also for a step that is not a number
  if (step_in_grid_steps >= static_cast<double>(per_output)) {
    ahead = per_output;
  } else if (step_in_grid_steps >= 1.0) {
    ahead = static_cast<long long>(step_in_grid_steps);  // truncation: floor of a positive
  }
  while (per_output % ahead != 0) --ahead;
  return (k / ahead + 1) * ahead;
}

std::string quality_function_name(int index) { return "QF" + std::to_string(index + 1); }

ContactGeometryInputs contact_geometry_inputs(const vehicle::VehicleTopology& vehicle,
                                              const vehicle::TrackParameters& track) {
  ContactGeometryInputs in{
      vehicle.wheel.profile == "S1002"
          ? contact::s1002_profile()
          : contact::read_profile_file(vehicle.wheel.profile, "vehicle.wheel.profile"),
      track.rail.profile == "60E1"
          ? contact::rail_60e1_profile()
          : contact::read_profile_file(track.rail.profile, "track.rail.profile"),
      {}};
  in.setup.rail_inclination_n = track.rail.inclination > 0.0 ? 1.0 / track.rail.inclination : 0.0;
  in.setup.gauge_m = track.rail.gauge_m;
  in.setup.flange_back_spacing_m = vehicle.wheel.flange_back_spacing_m;
  in.setup.nominal_rolling_radius_m = vehicle.wheel.nominal_radius_m;
  return in;
}

std::unique_ptr<contact::WheelRailGeometry> make_contact_geometry(
    const vehicle::VehicleTopology& vehicle, const vehicle::TrackParameters& track) {
  ContactGeometryInputs in = contact_geometry_inputs(vehicle, track);
  return std::make_unique<contact::WheelRailGeometry>(std::move(in.wheel), std::move(in.rail),
                                                      in.setup);
}

RunResult run_simulation(const RunInputs& in,
                         const std::function<void(const RunSample&)>& on_output) {
  const auto started = std::chrono::steady_clock::now();
  const SimulationSettings& set = in.settings;
  set.validate();
  if (in.stop_above) {
    if (in.stop_above->qf_index < 0 || in.stop_above->qf_index >= kQualityFunctionCount) {
      throw InputError("bound.value", "must name a QF (QF1..QF9)");
    }
    if (!std::isfinite(in.stop_above->above)) throw InputError("bound.above", "must be finite");
  }
  RunResult result;
  const double start = set.start_m;
  const double end = set.end_m.value_or(in.route_length_m);
  const double window_begin = set.qf_window_begin_m.value_or(start);
  const double window_end = set.qf_window_end_m.value_or(end);

  vehicle::ModelOptions model_options;
  model_options.speed_mps = in.speed_mps;
  model_options.start_arc_length_m = start;
  model_options.fastsim = set.fastsim;
  model_options.gravity_mps2 = in.gravity_mps2;
  model_options.irregularities = in.irregularities;
  vehicle::VehicleTrackModel model(in.vehicle, in.track, in.contact, in.route, model_options);
  const StateLayout& layout = model.layout();

  const auto finish = [&](RunStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
    if (status != RunStatus::kOk && status != RunStatus::kBounded) result.qf.fill(set.qf_penalty);
    if (status != RunStatus::kOk) result.qf_absolute.fill(std::numeric_limits<double>::quiet_NaN());
    result.wall_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    return result;
  };

  std::vector<double> y0;
  try {
    y0 = cached_equilibrium_state(model);
  } catch (const std::runtime_error& e) {
    return finish(RunStatus::kSolverFailed, e.what());
  }
  if (set.initial_lateral_offset_m != 0.0) {
    // The wheelsets are moved as rigid contact places them (roll and height follow the
    // profiles), so the disturbance is lateral only and does not hammer the wheels.
    const contact::RigidContact placed = in.contact.rigid_contact(set.initial_lateral_offset_m);
    for (std::size_t b = 0; b < in.vehicle.bodies.size(); ++b) {
      if (in.vehicle.bodies[b].rigid())
        y0[layout.body(b) + StateLayout::kY] += set.initial_lateral_offset_m;
    }
    for (std::size_t i = 0; i < layout.wheelset_count(); ++i) {
      y0[layout.wheelset(i) + StateLayout::kWsY] += set.initial_lateral_offset_m;
      y0[layout.wheelset(i) + StateLayout::kWsRoll] += placed.roll_rad;
      y0[layout.wheelset(i) + StateLayout::kWsZ] += placed.vertical_m;
    }
  }
  // The run's end is the integrator's stop time: no step, and so no polynomial a QF
  // integrates, reaches beyond it.
  const double t_end = (end - start) / in.speed_mps;
  ModelWithQuadratures system(model);
  y0.resize(system.size(), 0.0);
  Integrator integrator(system, y0, 0.0, set.solver, kContactQualityFunctions.size());
  integrator.set_stop_time(t_end);
  QualityFunctionIntegrals qf(layout, layout.size(), (window_begin - start) / in.speed_mps,
                              (window_end - start) / in.speed_mps,
                              in.speed_mps / (window_end - window_begin), kQuadratureScale);
  AbsoluteLateralAccelerations qf_absolute(
      layout, (window_begin - start) / in.speed_mps, (window_end - start) / in.speed_mps,
      in.speed_mps / (window_end - window_begin), [&](std::size_t body, double t_s) {
        const track::FrameGeometry g =
            in.route.at(start + in.speed_mps * t_s + in.vehicle.bodies[body].x_m);
        return in.speed_mps * in.speed_mps * g.curvature_1pm * std::cos(g.cant_angle_rad);
      });
  const StepObserver on_step = [&qf, &qf_absolute](const StepPolynomial& step) {
    qf.add_step(step);
    qf_absolute.add_step(step);
  };
  DerailmentWatch watch(layout, set.derailment, set.sample_step_m);
  std::vector<double> ydot(layout.size(), 0.0);
  vehicle::ModelOutputs outputs;
  const long long samples =
      static_cast<long long>(std::ceil((end - start) / set.sample_step_m - 1e-9));
  const long long per_output =
      std::max<long long>(1, std::llround(set.output_step_m / set.sample_step_m));

  // The QFs are integrated step by step over the integrator's polynomials (on_step,
  // QualityFunctionIntegrals); the samples serve the derailment checks, the run's extremes,
  // the bound's check and the history, and the integrator's steps do not depend on them, so
  // neither do the QFs. The samples lie on a grid of sample_step_m, but where one internal
  // step of the integrator spans several grid points the solution there is one interpolating
  // polynomial: sampling it finer adds model evaluations, not information. So the next sample
  // is as many grid steps ahead as the last internal step covered (at least one, never past
  // the next history row, so every row is a sample). Where the dynamics are fast (flange
  // contact) the steps are shorter than the grid and every grid point is a sample. The choice
  // depends on the integration only, not on whether a history is written, so runs with and
  // without one give the same results.
  long long previous = 0;
  std::vector<bool> loaded(layout.wheelset_count() * 2 * contact::kMaxContactsPerWheel, false);
  for (long long k = 0;;) {
    const double s = std::min(start + k * set.sample_step_m, end);
    if (k > 0) {
      const AdvanceResult step =
          integrator.advance_to(k == samples ? t_end : (s - start) / in.speed_mps, on_step);
      if (step.status != RunStatus::kOk) {
        result.statistics = integrator.statistics();
        return finish(step.status, step.message);
      }
    }
    const std::span<const double> y = integrator.state();
    if (!model.evaluate(integrator.time(), y.data(), ydot.data(), &outputs)) {
      result.statistics = integrator.statistics();
      return finish(RunStatus::kSolverFailed,
                    "state cannot be evaluated at s = " + std::to_string(s) + " m");
    }
    result.reached_m = s;
    for (std::size_t i = 0; i < layout.wheelset_count(); ++i) {
      result.max_relative_lateral_m =
          std::max(result.max_relative_lateral_m, std::abs(outputs.relative_lateral_m[i]));
      for (const auto& w : outputs.wheels[i]) {
        result.max_y_over_q = std::max(result.max_y_over_q, w.y_over_q());
      }
    }
    result.max_body_specific_force_mps2 = std::max(
        result.max_body_specific_force_mps2, std::abs(outputs.body_lateral_specific_force_mps2));
    for (std::size_t i = 0, bit = 0; i < layout.wheelset_count(); ++i) {
      for (const auto& w : outputs.wheels[i]) {
        for (const auto& p : w.points) {
          if (k > 0 && p.active != loaded[bit]) ++result.contact_changes;
          loaded[bit++] = p.active;
        }
      }
    }
    ++result.samples;
    if (on_output && (k % per_output == 0 || k == samples)) {
      on_output(RunSample{s, integrator.time(), y.first(layout.size()), ydot, &outputs, &layout});
    }
    const std::string derailed = watch.check(outputs, std::max<long long>(1, k - previous));
    if (!derailed.empty()) {
      result.statistics = integrator.statistics();
      return finish(RunStatus::kDerailed, derailed + " at s = " + std::to_string(s) + " m");
    }
    if (in.stop_above && qf.lower_bound(in.stop_above->qf_index) > in.stop_above->above) {
      result.statistics = integrator.statistics();
      result.qf = qf.values();
      const int q = in.stop_above->qf_index;
      return finish(RunStatus::kBounded,
                    quality_function_name(q) + " is at least " +
                        std::to_string(result.qf[static_cast<std::size_t>(q)]) +
                        " at s = " + std::to_string(s) + " m, above the bound " +
                        std::to_string(in.stop_above->above));
    }
    if (k == samples) break;
    previous = k;
    k = std::min(
        next_sample(k, integrator.last_step_s() * in.speed_mps / set.sample_step_m, per_output),
        samples);
  }
  result.statistics = integrator.statistics();
  result.qf = qf.values();
  result.qf_absolute = qf_absolute.values();
  return finish(RunStatus::kOk, "");
}

}  // namespace tcopt::sim
