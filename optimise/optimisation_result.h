#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "optimise/evaluation_log.h"

namespace tcopt::coordinator {

/// Why a run ended (Ceres style: outcomes are reported, not thrown).
enum class Termination {
  kConverged,        ///< a local method met its tolerances at a feasible point
  kEvaluationLimit,  ///< the evaluation limit (i_lim) stopped the run
  kGenerationLimit,  ///< a population method ran all its generations
  kPenaltyLimit,     ///< every outer penalty iteration ran and the point is still infeasible
  kFailure,          ///< the algorithm itself reported an error (see message)
  /// parallel_powell's restarts ran out (max_restarts) while the last one still gained more
  /// than restart_tolerance: the search was still descending, so it has not converged.
  kRestartLimit,
};

/// "converged", "evaluation_limit", "generation_limit", "penalty_limit", "failure",
/// "restart_limit".
std::string_view to_string(Termination termination);

/// A non-dominated point of the Pareto mode.
struct ParetoPoint {
  std::vector<double> coefficients;
  std::vector<double> objectives;  ///< the two objectives
  std::size_t evaluation = 0;      ///< its entry number in the log (1-based)
};

/// The outcome of one optimisation run.
struct OptimisationResult {
  Termination termination = Termination::kFailure;
  std::string message;
  /// The best evaluated point: the lowest objective among the feasible, usable runs; if
  /// there is none, the least infeasible usable run; failing that, the first one.
  LogEntry best;
  /// True when `best` is usable and within the feasibility tolerance.
  bool feasible = false;
  /// The initial point's evaluation (the first start's, for multi-start).
  LogEntry initial;
  /// Evaluations used (simulations requested), at most the settings' max_evaluations.
  int evaluations = 0;
  /// Outer penalty iterations of the (last) local run; generations for population methods.
  int iterations = 0;
  /// Pareto mode only: the non-dominated feasible usable points of the whole run, by the
  /// first objective ascending.
  std::vector<ParetoPoint> front;
  /// The parallel_points the run used (the setting, or the evaluator's parallelism for 0).
  int parallel_points = 0;
};

/// The best entry of `entries` by the rule of OptimisationResult::best; `entries` must not
/// be empty.
const LogEntry& select_best(const std::vector<LogEntry>& entries, double feasibility_tolerance);

/// The non-dominated feasible usable entries (two objectives), by the first ascending.
std::vector<ParetoPoint> pareto_front(const std::vector<LogEntry>& entries,
                                      double feasibility_tolerance);

}  // namespace tcopt::coordinator
