#pragma once

#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "common/sim/integrator_options.h"
#include "common/sim/ode_system.h"
#include "common/sim/run_status.h"

namespace tcopt::sim {

/// Counters of one run, for summaries and benchmarks.
struct IntegratorStatistics {
  long long steps = 0;                     ///< internal steps taken
  long long rhs_evaluations = 0;           ///< calls of OdeSystem::derivatives by the method
  long long jacobian_rhs_evaluations = 0;  ///< calls spent on difference-quotient Jacobians
  long long jacobian_evaluations = 0;      ///< dense Jacobians formed
  long long error_test_failures = 0;       ///< rejected steps (local error too large)
  long long convergence_failures = 0;      ///< Newton iterations that did not converge
  long long nonlinear_iterations = 0;      ///< Newton iterations over every step attempt
  long long linear_setups = 0;             ///< Newton matrices formed and factored
  double last_step_s = 0.0;                ///< size of the last internal step in s
};

/// Outcome of one advance_to() call.
struct AdvanceResult {
  RunStatus status = RunStatus::kOk;  ///< kOk, kSolverFailed or kTimeout
  std::string message;                ///< why, when status is not kOk
};

/// One internal step as its interpolating polynomial: the state on [t_begin_s, t_end_s] is
/// y_i(t) = sum_k taylor[k * size + i] (t - t_end_s)^k, k = 0..order (CVODE's Nordsieck
/// history, the polynomial CVodeGetDky evaluates). Consecutive steps' polynomials meet at
/// their common end (BDF's interpolant passes through the previous solution values).
struct StepPolynomial {
  double t_begin_s = 0.0;
  double t_end_s = 0.0;
  int order = 0;
  std::size_t size = 0;
  std::span<const double> taylor;  ///< (order + 1) * size coefficients
  /// The coefficients of state i, lowest power first.
  std::span<const double> state(std::size_t i, std::vector<double>& scratch) const {
    scratch.resize(static_cast<std::size_t>(order) + 1);
    for (int k = 0; k <= order; ++k) scratch[static_cast<std::size_t>(k)] = taylor[k * size + i];
    return scratch;
  }
};

/// Called after every internal step taken by advance_to(t, on_step).
using StepObserver = std::function<void(const StepPolynomial&)>;

/// Stiff integrator: CVODE's BDF (Gear) method with Newton iteration and a dense direct
/// linear solver whose Jacobian comes from difference quotients. Owns every SUNDIALS
/// object (RAII); none of their types appear here. A failure of any kind is reported as a
/// status, never thrown: after a non-kOk result the integrator stays failed.
class Integrator {
 public:
  /// `system` must outlive the integrator. `y0` has system.size() entries, all finite.
  /// Throws InputError when `options` are invalid and std::runtime_error when SUNDIALS
  /// cannot allocate.
  /// The last `unchecked_states` states (quadratures: states nothing else depends on) are
  /// integrated with the others but left out of the local error test and of Newton's
  /// convergence test (error_weights in integrator.cc), so they change the steps and the
  /// iterations only through rounding. At least one state must be checked.
  Integrator(OdeSystem& system, std::span<const double> y0, double t0_s,
             const IntegratorOptions& options, std::size_t unchecked_states = 0);
  ~Integrator();
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  /// Integrates to `t_out_s` (> time()) and interpolates the state there.
  AdvanceResult advance_to(double t_out_s);
  /// The same, one internal step at a time, calling `on_step` after each (CV_ONE_STEP: the
  /// same steps as advance_to(t_out_s)). Steps may end beyond t_out_s, up to the stop time.
  AdvanceResult advance_to(double t_out_s, const StepObserver& on_step);
  /// No internal step ends beyond `t_stop_s` (CVodeSetStopTime): the last step of a run
  /// ends there, so no polynomial is extrapolated past the run's end.
  void set_stop_time(double t_stop_s);

  double time() const;
  /// The state at time(); valid until the next advance_to().
  std::span<const double> state() const;
  IntegratorStatistics statistics() const;
  /// Size of the last internal step in s (0 before the first); cheaper than statistics().
  double last_step_s() const;
  /// Wall time spent inside advance_to() so far, in s.
  double wall_time_s() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tcopt::sim
