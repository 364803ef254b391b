#pragma once

#include <memory>
#include <span>
#include <string>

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

/// Stiff integrator: CVODE's BDF (Gear) method with Newton iteration and a dense direct
/// linear solver whose Jacobian comes from difference quotients. Owns every SUNDIALS
/// object (RAII); none of their types appear here. A failure of any kind is reported as a
/// status, never thrown: after a non-kOk result the integrator stays failed.
class Integrator {
 public:
  /// `system` must outlive the integrator. `y0` has system.size() entries, all finite.
  /// Throws InputError when `options` are invalid and std::runtime_error when SUNDIALS
  /// cannot allocate.
  Integrator(OdeSystem& system, std::span<const double> y0, double t0_s,
             const IntegratorOptions& options);
  ~Integrator();
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  /// Integrates to `t_out_s` (> time()) and interpolates the state there.
  AdvanceResult advance_to(double t_out_s);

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
