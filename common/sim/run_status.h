#pragma once

#include <optional>
#include <string_view>

namespace tcopt::sim {

/// Outcome of one evaluation (a simulation of one case with one set of coefficients).
/// A failed run is a result with a status, never a lost job.
enum class RunStatus {
  kOk,            ///< ran to the end of the route
  kDerailed,      ///< flange climb, wheel lift-off or lateral displacement past the flange
  kSolverFailed,  ///< the integrator failed (error test, convergence, non-finite state, step limit)
  kTimeout,       ///< the case's wall-clock limit per simulation was reached
  kInvalidInput,  ///< the case or coefficients were rejected before running
  kWorkerFailed,  ///< the service gave up after the job killed or lost workers repeatedly
  /// stopped early: a QF's lower bound passed the job's bound (RunInputs::stop_above); the
  /// QFs are lower bounds of the full run's
  kBounded,
};

/// Wire and file spelling: "ok", "derailed", "solver_failed", "timeout", "invalid_input",
/// "worker_failed", "bounded".
std::string_view to_string(RunStatus status);
std::optional<RunStatus> run_status_from_string(std::string_view text);

}  // namespace tcopt::sim
