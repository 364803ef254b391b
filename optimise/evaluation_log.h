#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "common/sim/run_status.h"

namespace tcopt::coordinator {

/// Where in the run a point was asked for.
struct PointTag {
  /// "penalty" (a local method's outer iteration), "global" (parallel_powell's quasi-random
  /// points), "population" (a generation) or "polish".
  std::string phase;
  /// The outer penalty iteration (local methods) or the generation (population methods,
  /// 0 = initial population), 0-based.
  int iteration = 0;
  /// The multi-start index, 0 when there is one start.
  int start = 0;
  /// Weight r of the exterior penalty the point's penalised objective uses.
  double penalty_weight = 0.0;
};

/// One evaluation (simulation) as the seed's post-processor records it (steps.csv).
struct LogEntry {
  std::size_t evaluation = 0;  ///< 1-based, in the order the evaluations were requested
  PointTag tag;
  std::vector<double> coefficients;
  sim::RunStatus status = sim::RunStatus::kOk;
  std::string message;  ///< the run's message, or why its objective is the failure value
  bool from_store = false;
  std::map<std::string, double> values;
  /// The objective(s) as the optimiser saw them (the failure value for an unusable run).
  std::vector<double> objectives;
  /// The objective is the failure value, or (bounded) a lower bound of the run's.
  bool failed = false;
  /// A bounded evaluation stopped early (status bounded): objectives hold lower bounds.
  bool bounded = false;
  double max_violation = 0.0;  ///< largest normalised constraint violation (0 = feasible)
  double violation_sum_of_squares = 0.0;
  /// objectives[0] + penalty_weight * violation_sum_of_squares.
  double penalised = 0.0;
};

/// Every evaluation of a run in order. A listener sees each entry as it is appended, before
/// the optimiser is given the value, so a caller can write it to disk at once.
class EvaluationLog {
 public:
  using Listener = std::function<void(const LogEntry&)>;

  void set_listener(Listener listener) { listener_ = std::move(listener); }
  /// Numbers the entry (1-based) and appends it.
  const LogEntry& append(LogEntry entry);
  const std::vector<LogEntry>& entries() const { return entries_; }
  std::size_t size() const { return entries_.size(); }

  /// The union of the named values of every entry, sorted.
  std::vector<std::string> value_names() const;

  /// Writes steps.csv: evaluation, phase, iteration, start, one column per coefficient, one
  /// per named value in `value_names` (empty cell when absent), objective_1..m, penalised,
  /// max_violation, status, from_store, message.
  void write_csv(const std::string& path, const std::vector<std::string>& coefficient_names,
                 const std::vector<std::string>& value_names) const;

 private:
  std::vector<LogEntry> entries_;
  Listener listener_;
};

}  // namespace tcopt::coordinator
