#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "report/design_limit_table.h"

namespace tcopt::coordinator::report {

/// One evaluated point of an optimisation as `tcopt optimise` records it.
struct EvaluatedPoint {
  int evaluation = 0;                    ///< 1-based
  std::vector<double> coefficients;      ///< every A'_i of the curve, highest order first
  std::map<std::string, double> values;  ///< QF1..QF9 and the criteria the worker returned
  double objective = 0.0;                ///< as the optimiser saw it (failure value if unusable)
  bool usable = false;                   ///< status ok and the objective computed
  std::string status;
};

/// What one case's optimisation produced: `tcopt optimise`'s optimum.json and steps.csv.
struct CaseOutcome {
  std::string name;
  std::string objective;  ///< objective label, e.g. "QF2"
  std::string termination;
  std::string message;
  std::vector<std::string> coefficient_names;  ///< "A9", "A8", ...
  int evaluations = 0;
  int max_evaluations = 0;
  double wall_time_s = 0.0;
  EvaluatedPoint initial;
  EvaluatedPoint optimum;
  std::vector<EvaluatedPoint> steps;  ///< every evaluation in order
  /// optimum.json's best_known (a run with best known optima): the best known value of the
  /// case and the run's gap to it in %, each nullopt when not recorded.
  std::optional<double> best_known;
  std::optional<double> best_known_gap_percent;
  /// optimum.json's design-limit checks of the initial curve and of the optimum (empty when
  /// it records none).
  std::vector<DesignLimitCheck> initial_limits;
  std::vector<DesignLimitCheck> optimum_limits;

  /// 100 (f_initial - f_optimum) / |f_initial|; nullopt when either is unusable or f = 0.
  std::optional<double> improvement_percent() const;
};

/// Reads `run_directory`/optimum.json and steps.csv. Throws std::runtime_error naming the
/// file when either is missing or malformed.
CaseOutcome read_case_outcome(const std::filesystem::path& run_directory);

/// Why the case cannot be reported (the initial or the optimum run unusable), or "" when it
/// can.
std::string unusable_reason(const CaseOutcome& outcome);

/// Relative change of `after` against `before` in percent (negative: smaller); nullopt when
/// `before` is 0.
std::optional<double> change_percent(double before, double after);

}  // namespace tcopt::coordinator::report
