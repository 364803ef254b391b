#pragma once
// One optimisation of a case through the evaluation service and everything it writes: the
// code path of `tcopt optimise`, also run by `tcopt campaign` for each of its optimisations.

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "client/service_session.h"
#include "optimise/best_known.h"
#include "optimise/prepared_optimisation.h"

namespace tcopt::cli {

using coordinator::ServiceSession;

using coordinator::prepare_optimisation;
using coordinator::PreparedOptimisation;

/// Where and how an optimisation runs and what it writes.
struct OptimisationRunOptions {
  std::filesystem::path out_dir;     // output directory, created if missing
  double batch_timeout_s = 86400.0;  // seconds one batch of evaluations may take, > 0
  bool plot = true;                  // draw the figures
  bool record = true;  // simulate the initial and optimum curves into DIR/initial, DIR/optimum
  double shape_step_m = 0.5;  // spacing of the samples in DIR/shapes.csv, m, > 0
  bool progress_line = true;  // the terminal progress line (off when runs share a terminal)
  // Called after each evaluation, from the run's thread, with the evaluations so far and the
  // worker seconds they took (runs side by side share one line and are ranked by it).
  std::function<void(int evaluations, double evaluate_s)> on_evaluation;
  // The priority of each submission (coordinator::ServiceEvaluatorOptions::priority).
  std::function<int()> priority;
  // When set, the run's progress as JSON (state, evaluations, budget, objective, best,
  // termination, message), replaced whole after each evaluation and at the end: what the
  // coordinator's status of a hosted optimisation reads (docs/service.md).
  std::filesystem::path progress_file;
  // When set, optimum.json's "best_known" says how far the result is from the best known
  // optimum of the case (optimise/best_known.h), and so does the result line.
  std::optional<coordinator::BestKnownOptima> best_known;
};

/// What a finished optimisation reports (also written to DIR/optimum.json).
struct OptimisationSummary {
  nlohmann::json report;  ///< optimum.json's content
  std::string termination;
  int evaluations = 0;
  double initial_objective = 0.0;
  double best_objective = 0.0;
  bool initial_usable = false;
  bool best_usable = false;
  double wall_time_s = 0.0;
};

/// Runs the prepared optimisation through the service of `session` and writes
/// DIR/steps.csv, DIR/optimum.json, DIR/shapes.csv, the figures, and (with `record`) the
/// `tcopt simulate` outputs of the initial and optimum curves in DIR/initial/ and
/// DIR/optimum/. Progress and a result line go to `out`.
OptimisationSummary run_optimisation(const PreparedOptimisation& prepared,
                                     const ServiceSession& session,
                                     const OptimisationRunOptions& options, std::ostream& out);

}  // namespace tcopt::cli
