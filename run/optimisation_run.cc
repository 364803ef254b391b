#include "run/optimisation_run.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <fstream>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <thread>

#include "client/service_batch_evaluator.h"
#include "client/study_progress.h"
#include "common/util/input_error.h"
#include "optimise/conditions_batch_evaluator.h"
#include "optimise/optimiser.h"
#include "optimise/optimum_report.h"
#include "optimise/shape_table.h"
#include "run/optimisation_outputs.h"

namespace tcopt::cli {
namespace {

/// The service evaluators of one optimisation: one per condition, all on the same service,
/// so that a candidate's jobs of every condition are submitted together and run on
/// different workers at once.
struct RunEvaluators {
  std::vector<std::unique_ptr<coordinator::ServiceBatchEvaluator>> services;
  std::unique_ptr<coordinator::ConditionsBatchEvaluator> over_conditions;

  coordinator::BatchEvaluator& evaluator() {
    return over_conditions ? static_cast<coordinator::BatchEvaluator&>(*over_conditions)
                           : *services.front();
  }
  double evaluate_seconds() const {
    double s = 0.0;
    for (const auto& e : services) s += e->evaluate_seconds();
    return s;
  }
};

RunEvaluators make_evaluators(const PreparedOptimisation& p, const ServiceSession& session,
                              const OptimisationRunOptions& o) {
  const coordinator::OptimisedTransitions& transitions = *p.transitions;
  coordinator::ServiceEvaluatorOptions so;
  so.api_endpoint = session.endpoint;
  so.keys = session.keys;
  so.batch_timeout_s = o.batch_timeout_s;
  so.priority = o.priority;
  // The worker takes every A'_i of the case's polynomial, highest order first (the order of
  // its terms), never the optimiser's free variables. Separate curves of several
  // transitions are written into the case instead, one campaign per point.
  if (transitions.sharing() == coordinator::CoefficientSharing::kShared) {
    so.to_job_coefficients = [t = p.transitions](const std::vector<double>& x) {
      return t->full(x);
    };
  }
  auto service_for = [&](const nlohmann::json& job_case, const std::string& endpoint) {
    coordinator::ServiceEvaluatorOptions options = so;
    options.api_endpoint = endpoint;
    if (transitions.sharing() != coordinator::CoefficientSharing::kShared) {
      options.to_job_case = [t = p.transitions, base = job_case](const std::vector<double>& x) {
        return t->case_with(base, x);
      };
    }
    return std::make_unique<coordinator::ServiceBatchEvaluator>(job_case, options);
  };
  RunEvaluators e;
  if (p.condition_jobs.empty()) {
    e.services.push_back(service_for(p.job_case, session.endpoint));
    return e;
  }
  std::vector<coordinator::ConditionWeight> weights;
  std::vector<coordinator::BatchEvaluator*> evaluators;
  for (std::size_t c = 0; c < p.condition_jobs.size(); ++c) {
    e.services.push_back(service_for(p.condition_jobs[c], e.services.empty()
                                                              ? session.endpoint
                                                              : e.services[0]->api_endpoint()));
    weights.push_back({p.parsed.conditions[c].name, p.parsed.conditions[c].weight});
    evaluators.push_back(e.services.back().get());
  }
  e.over_conditions = std::make_unique<coordinator::ConditionsBatchEvaluator>(
      weights, p.aggregate, evaluators, p.problem.initial);
  return e;
}

/// The terminal line and the dashboard follow the optimiser's objective (the failure value
/// for an unusable run) and the best usable one so far, with its curve's shape.
coordinator::StudyProgressOptions progress_options(const PreparedOptimisation& p,
                                                   const ServiceSession& session,
                                                   const OptimisationRunOptions& o) {
  coordinator::StudyProgressOptions po;
  po.endpoint = session.endpoint;
  po.keys = session.keys;
  po.label = p.parsed.name + " (" + std::string(to_string(p.spec.settings.algorithm)) + ")";
  po.objective = p.problem.objectives.front().label();
  po.budget = p.spec.settings.max_evaluations;
  po.coefficient_names = p.problem.coefficient_names;
  po.terminal = o.progress_line;
  po.shape = [&p](const std::vector<double>& x) {
    std::vector<proto::ShapeSample> samples;
    try {
      const track::Route route(p.transitions->route_with(p.parsed.route, x));
      const int section = p.transitions->transitions().front().section;
      for (const auto& s : coordinator::sample_transition(route, section, 0.5)) {
        samples.push_back({s.l_m, s.k_1pm, s.h_m});
      }
    } catch (const InputError&) {
      // A curve the route refuses has no shape; its evaluation says why.
    }
    return samples;
  };
  return po;
}

/// The progress file of OptimisationRunOptions: written to a temporary file beside it and
/// renamed over it, so that a reader (the coordinator) never sees half a file. A file that
/// cannot be written costs the run nothing but a warning: the outputs are what counts.
class ProgressFile {
 public:
  ProgressFile(std::filesystem::path path, const PreparedOptimisation& p) : path_(std::move(path)) {
    state_ = {{"state", "running"},
              {"evaluations", 0},
              {"budget", p.spec.settings.max_evaluations},
              {"objective", p.problem.objectives.front().label()},
              {"best", nullptr},
              {"termination", ""},
              {"message", ""}};
  }

  void evaluation(std::size_t evaluation, double objective, bool usable) {
    state_["evaluations"] = evaluation;
    if (usable && (state_["best"].is_null() || objective < state_["best"].get<double>())) {
      state_["best"] = objective;
    }
    write();
  }

  void end(const std::string& state, const std::string& termination, const std::string& message) {
    state_["state"] = state;
    state_["termination"] = termination;
    state_["message"] = message;
    write();
  }

 private:
  void write() {
    if (path_.empty()) return;
    const std::filesystem::path temporary = path_.string() + ".tmp";
    std::error_code error;
    {
      std::ofstream file(temporary, std::ios::trunc);
      file << state_.dump() << '\n';
      if (!file) error = std::make_error_code(std::errc::io_error);
    }
    if (!error) std::filesystem::rename(temporary, path_, error);
    if (error && !warned_) {
      spdlog::warn("optimise: cannot write the progress file {}: {}", path_.string(),
                   error.message());
      warned_ = true;
    }
  }

  std::filesystem::path path_;
  nlohmann::json state_;
  bool warned_ = false;
};

}  // namespace

OptimisationSummary run_optimisation(const PreparedOptimisation& p, const ServiceSession& session,
                                     const OptimisationRunOptions& o, std::ostream& out) {
  require_positive("shape_step_m", o.shape_step_m);
  std::filesystem::create_directories(o.out_dir);
  const auto started = std::chrono::steady_clock::now();
  RunEvaluators evaluators = make_evaluators(p, session, o);
  // The busy fraction counts from here: the embedded service's start is not the run's.
  const auto optimisation_started = std::chrono::steady_clock::now();
  coordinator::StudyProgress progress(progress_options(p, session, o));
  ProgressFile progress_file(o.progress_file, p);
  coordinator::EvaluationLog log;
  log.set_listener([&](const coordinator::LogEntry& e) {
    spdlog::info("evaluation {}: objective {} ({}{})", e.evaluation, e.objectives.front(),
                 sim::to_string(e.status), e.from_store ? ", from the store" : "");
    const bool usable =
        !e.failed && e.max_violation <= p.spec.settings.penalty.feasibility_tolerance;
    progress.add(static_cast<std::int64_t>(e.evaluation), e.objectives.front(), usable,
                 e.coefficients);
    progress_file.evaluation(e.evaluation, e.objectives.front(), usable);
    if (o.on_evaluation) {
      o.on_evaluation(static_cast<int>(e.evaluation), evaluators.evaluate_seconds());
    }
  });
  out << "optimise: " << to_string(p.spec.settings.algorithm) << " on "
      << p.problem.objectives.front().label() << ", at most " << p.spec.settings.max_evaluations
      << " evaluation(s) of " << p.parsed.name << " (" << p.transitions->transitions().size()
      << " transition(s), " << to_string(p.transitions->sharing()) << " coefficients)\n";
  coordinator::OptimisationResult result;
  try {
    result = coordinator::optimise(p.problem, p.spec.settings, evaluators.evaluator(), log);
  } catch (const std::exception& e) {
    progress_file.end("failed", "", e.what());
    throw;
  }
  progress.finish();
  const auto optimisation_ended = std::chrono::steady_clock::now();

  RunRecord record;
  record.result = &result;
  record.log = &log;
  record.wall_time_s = std::chrono::duration<double>(optimisation_ended - started).count();
  record.optimisation_s =
      std::chrono::duration<double>(optimisation_ended - optimisation_started).count();
  record.evaluate_s = evaluators.evaluate_seconds();
  record.worker_slots = evaluators.evaluator().parallelism();
  record.over_conditions = evaluators.over_conditions.get();
  try {
    OptimisationSummary summary = write_optimisation_outputs(p, record, o, out);
    // Done only once every output is written: then the directory can be fetched.
    progress_file.end("done", summary.termination, "");
    return summary;
  } catch (const std::exception& e) {
    progress_file.end("failed", "", e.what());
    throw;
  }
}

}  // namespace tcopt::cli
