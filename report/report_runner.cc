#include "report/report_runner.h"

#include <unistd.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <thread>

#include "client/local_service.h"
#include "common/case/case.h"
#include "common/track/route.h"
#include "common/util/child_process.h"
#include "common/util/csv_writer.h"
#include "common/util/input_error.h"
#include "common/util/json_reader.h"
#include "common/util/utc_time.h"
#include "evaluation/job_evaluator.h"
#include "proto/case_hash.h"
#include "report/condition_study_run.h"
#include "report/reference_runs.h"
#include "report/report_optimisations.h"
#include "report/report_plan.h"
#include "report/report_simulation.h"
#include "report/report_tables.h"
#include "report/report_values.h"
#include "report/shape_selection.h"

namespace tcopt::coordinator::report {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot be read");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

/// First line of a shell command's output ("" if it fails); for the provenance only.
std::string command_output(const std::string& command) {
  FILE* pipe = popen((command + " 2>/dev/null").c_str(), "r");
  if (pipe == nullptr) return "";
  std::array<char, 256> buffer{};
  std::string out;
  while (std::fgets(buffer.data(), buffer.size(), pipe) != nullptr) out += buffer.data();
  pclose(pipe);
  const auto end = out.find('\n');
  return end == std::string::npos ? out : out.substr(0, end);
}

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string source_revision(const fs::path& directory) {
  const std::string dir = shell_quote(directory.empty() ? "." : directory.string());
  const std::string commit = command_output("git -C " + dir + " rev-parse HEAD");
  if (commit.empty()) return "unknown (not a git checkout)";
  const std::string subject = command_output("git -C " + dir + " log -1 --format=%s");
  const std::string dirty =
      command_output("git -C " + dir + " status --porcelain --untracked-files=no");
  return commit + (dirty.empty() ? "" : " with uncommitted changes") + " (\"" + subject + "\")";
}

/// The case as the report runs it (self-contained, so its copy may live anywhere), with the
/// evaluation limit replaced by the budget.
nlohmann::json case_for_run(const PlannedCase& pc, const std::optional<int>& budget) {
  nlohmann::json content = pc.content;
  if (budget) content["optimisation"]["optimiser"]["max_evaluations"] = *budget;
  return content;
}

struct RunningCase {
  const PlannedCase* planned = nullptr;
  fs::path directory;
  fs::path case_file;  ///< the case as run, kept with its outputs
};

/// history.csv of one curve of the dynamics case: the optimise run's own simulation when it
/// wrote one, else a simulation of the coefficients started here.
struct DynamicsRun {
  fs::path directory;
  std::optional<ReportSimulation> simulation;
};

DynamicsRun start_dynamics_run(const RunningCase& rc, const std::string& which,
                               const std::vector<double>& coefficients) {
  DynamicsRun run;
  run.directory = rc.directory / which;
  if (fs::exists(run.directory / "history.csv")) return run;
  fs::create_directories(run.directory);
  run.simulation.emplace(rc.case_file, coefficients, run.directory);
  return run;
}

void copy_into(const fs::path& from, const fs::path& to) {
  fs::create_directories(to.parent_path());
  fs::copy_file(from, to, fs::copy_options::overwrite_existing);
}

/// Every case's directory under `staging`/runs/ with the case as it is run.
std::vector<RunningCase> stage_cases(const ReportPlan& plan, const std::optional<int>& budget,
                                     const fs::path& staging) {
  std::vector<RunningCase> running;
  for (const PlannedCase& pc : plan.cases) {
    RunningCase rc;
    rc.planned = &pc;
    rc.directory = staging / "runs" / pc.name;
    fs::create_directories(rc.directory);
    rc.case_file = rc.directory / (pc.name + ".json");
    write_text(rc.case_file, case_for_run(pc, budget).dump(2) + "\n");
    running.push_back(std::move(rc));
  }
  return running;
}

LocalServiceOptions embedded_service(const ReportOptions& o, const std::string& binary) {
  LocalServiceOptions lo;
  lo.workers = o.workers;
  lo.threads_per_worker = o.threads_per_worker;
  lo.tcopt_binary = binary;
  lo.store_directory = o.store;
  lo.log_level = o.log_level;
  // The optimisations are ranked by work left; a prefetched job would defeat the order.
  lo.prefetch = 0;
  lo.validate();
  return lo;
}

/// Progress on stderr until `optimised`: the cases finished so far. Throws ReportFailed when
/// stopped by a signal or past the deadline.
void wait_for_optimisations(const std::atomic<bool>& optimised, const ReportOptions& o,
                            Clock::time_point started, Clock::time_point deadline,
                            const std::vector<RunningCase>& running, const fs::path& staging) {
  for (auto last_print = Clock::now() - std::chrono::hours(1); !optimised;) {
    if (o.stop != nullptr && o.stop->load()) {
      throw ReportFailed("stopped by a signal; the report in " + o.out.string() +
                         " was left as it was, the runs so far are in " + staging.string());
    }
    if (Clock::now() > deadline) {
      throw ReportFailed("the optimisations did not finish within --timeout-s; the report in " +
                         o.out.string() + " was left as it was, the runs so far are in " +
                         staging.string());
    }
    if (Clock::now() - last_print > std::chrono::seconds(30)) {
      int finished = 0;
      for (const RunningCase& rc : running) finished += fs::exists(rc.directory / "optimum.json");
      std::cerr << "report: " << finished << " of " << running.size() << " case(s) done, "
                << static_cast<long>(seconds_since(started)) << " s\n";
      last_print = Clock::now();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
}

/// Each case's outcome (an empty one for a case that failed, named in `failures`).
std::vector<CaseOutcome> read_outcomes(const std::vector<RunningCase>& running,
                                       const std::vector<std::string>& optimisation_errors,
                                       std::vector<std::string>& failures) {
  std::vector<CaseOutcome> outcomes;
  for (std::size_t i = 0; i < running.size(); ++i) {
    const RunningCase& rc = running[i];
    const std::string where = " (outputs: " + rc.directory.string() + ")";
    if (i < optimisation_errors.size() && !optimisation_errors[i].empty()) {
      failures.push_back(rc.planned->name + ": " + optimisation_errors[i] + where);
      outcomes.emplace_back();
      continue;
    }
    try {
      outcomes.push_back(read_case_outcome(rc.directory));
    } catch (const std::exception& e) {
      failures.push_back(rc.planned->name + ": " + e.what() + where);
      outcomes.emplace_back();
      continue;
    }
    if (const std::string why = unusable_reason(outcomes.back()); !why.empty()) {
      failures.push_back(rc.planned->name + ": " + why + where);
    }
  }
  return outcomes;
}

/// The search of every case (curvature, cant and ramp of every tested curve, from the
/// optimisation's own shapes.csv).
void queue_search_figures(const ReportPlan& plan, const std::vector<RunningCase>& running,
                          const fs::path& figures, FigureBatch& batch, ReportData& data) {
  for (std::size_t i = 0; i < plan.cases.size(); ++i) {
    const PlannedCase& pc = plan.cases[i];
    const std::string png = "search-" + pc.name + ".png";
    const std::string title = (pc.figure.empty() ? "" : pc.figure + " analogue: ") + pc.name;
    batch.add({"report-search",
               {"--shapes", (running[i].directory / "shapes.csv").string(), "--steps",
                (running[i].directory / "steps.csv").string(), "--optimum",
                (running[i].directory / "optimum.json").string(), "--title", title, "--out",
                (figures / png).string()},
               {figures / png}},
              "figure " + png);
    data.figures["search:" + pc.name] = "figures/" + png;
  }
}

/// Fig. 7: the chosen curves of several optimisations side by side.
void queue_shapes_figure(const ReportPlan& plan, const std::vector<RunningCase>& running,
                         const std::vector<CaseOutcome>& outcomes, const fs::path& staging,
                         FigureBatch& batch, ReportData& data, std::vector<std::string>& failures) {
  if (plan.shape_curves.empty()) return;
  const fs::path figures = staging / "figures";
  const std::string& first = plan.find(plan.shape_curves.front().case_name, "shape_curves").name;
  std::vector<SelectedShape> curves;
  std::string labels = "INIT";
  for (std::size_t i = 0; i < plan.cases.size(); ++i) {
    if (plan.cases[i].name == first)
      curves.push_back({running[i].directory / "shapes.csv", outcomes[i].initial.evaluation});
  }
  for (const auto& shape : plan.shape_curves) {
    for (std::size_t i = 0; i < plan.cases.size(); ++i) {
      if (plan.cases[i].name != shape.case_name) continue;
      curves.push_back({running[i].directory / "shapes.csv", outcomes[i].optimum.evaluation});
    }
    labels += "," + shape.label;
  }
  const fs::path csv = staging / "runs" / "optimum-shapes.csv";
  try {
    write_selected_shapes(curves, csv.string());
    batch.add({"report-shapes",
               {"--csv", csv.string(), "--labels", labels, "--out",
                (figures / "fig7-shapes.png").string()},
               {figures / "fig7-shapes.png"}},
              "figure fig7-shapes.png");
  } catch (const std::exception& e) {
    failures.push_back(std::string("figure fig7-shapes.png: ") + e.what());
  }
  data.figures["shapes"] = "figures/fig7-shapes.png";
}

/// Figs. 8-9: waits for the dynamics case's two simulations and queues their figures.
void queue_dynamics_figures(const ReportPlan& plan, std::size_t dynamics_index,
                            std::pair<DynamicsRun, DynamicsRun>& dynamics, const fs::path& figures,
                            FigureBatch& batch, ReportData& data,
                            std::vector<std::string>& failures) {
  for (DynamicsRun* run : {&dynamics.first, &dynamics.second}) {
    if (!run->simulation) continue;
    const SimulationDone done = run->simulation->wait();
    if (!done.error.empty()) {
      failures.push_back("simulation " + run->directory.string() + ": " + done.error);
    } else if (!done.every_run_ok) {
      failures.push_back("simulation " + run->directory.string() +
                         " (a run ended early: see its summary.json)");
    }
  }
  const std::string label = plan.shape_curves.empty() ? "optimum" : [&] {
    for (const auto& s : plan.shape_curves) {
      if (s.case_name == plan.dynamics_case) return s.label;
    }
    return std::string("optimum");
  }();
  const PlannedCase& dc = plan.cases[dynamics_index];
  const track::Route route(cases::parse_case(dc.content, dc.name).route);
  std::string transition;
  for (int s = 0; s < route.section_count() && transition.empty(); ++s) {
    if (route.section_kind(s) != track::SectionKind::kTransition) continue;
    transition = format_number(route.section_begin(s)) + "," +
                 format_number(route.section_begin(s) + route.section_length(s));
  }
  if (failures.empty()) {
    batch.add({"report-dynamics",
               {"--initial", (dynamics.first.directory / "history.csv").string(), "--optimum",
                (dynamics.second.directory / "history.csv").string(), "--label-optimum", label,
                "--transition-m", transition, "--out-displacements",
                (figures / "fig8-displacements.png").string(), "--out-accelerations",
                (figures / "fig9-accelerations.png").string()},
               {figures / "fig8-displacements.png", figures / "fig9-accelerations.png"}},
              "figures fig8-displacements.png, fig9-accelerations.png");
  }
  data.figures["displacements"] = "figures/fig8-displacements.png";
  data.figures["accelerations"] = "figures/fig9-accelerations.png";
}

/// Each case's hash (proto::case_hash of its self-contained content, the optimisation section
/// included), so that a test can tell whether docs/results.md is still of the cases in the tree.
std::string case_hashes(const ReportPlan& plan) {
  std::string out;
  const auto add = [&](const std::string& name, const nlohmann::json& content) {
    out += (out.empty() ? "" : ", ") + ("`" + name + "` ") + proto::case_hash(content);
  };
  for (const PlannedCase& pc : plan.cases) add(pc.name, pc.content);
  for (const ConditionStudyPlan& study : plan.condition_studies) add(study.name, study.content);
  return out;
}

/// Where the numbers come from, as the report's first table shows it.
std::vector<std::pair<std::string, std::string>> provenance(
    const ReportOptions& o, const ReportPlan& plan, const std::string& generated,
    const std::string& source, double wall_time_s, double references_s) {
  const PlannedCase& any = plan.cases.front();
  int case_limit = 0;
  if (any.content["optimisation"].contains("optimiser")) {
    case_limit = any.content["optimisation"]["optimiser"].value("max_evaluations", 100);
  }
  return {{"generated", generated + " (started)"},
          {"source", source},
          {"model version (the service's job evaluator)",
           evaluation::make_job_evaluator()->model_version()},
          {"command", "`" + o.command_line + "`"},
          {"evaluation limit i_lim", o.budget ? std::to_string(*o.budget) +
                                                    " (--budget; the cases ask for " +
                                                    std::to_string(case_limit) + ")"
                                              : std::to_string(case_limit) + " (the cases' own)"},
          {"service", "embedded, " + std::to_string(o.workers) + " worker process(es) x " +
                          std::to_string(o.threads_per_worker) + " thread(s); the " +
                          std::to_string(plan.cases.size()) +
                          " optimisation(s) ran side by side, sharing the workers"},
          {"case hashes", case_hashes(plan)},
          {"wall time", format_value(wall_time_s, 4) + " s in all; reference curves " +
                            format_value(references_s, 3) +
                            " s (simulated one after another in the report process while the "
                            "optimisations ran)"}};
}

/// Figures and data first, results.md last (renamed into place).
void publish(const fs::path& out, const fs::path& staging, const std::vector<RunningCase>& running,
             const std::vector<ConditionStudyRun>& studies) {
  fs::create_directories(out / "figures");
  for (const auto& entry : fs::directory_iterator(staging / "figures")) {
    copy_into(entry.path(), out / "figures" / entry.path().filename());
  }
  for (const RunningCase& rc : running) {
    for (const char* file : {"steps.csv", "optimum.json"}) {
      copy_into(rc.directory / file, out / "results-data" / rc.planned->name / file);
    }
  }
  for (const ConditionStudyRun& study : studies) study.publish(out);
  const fs::path temporary = out / ".results.md.partial";
  copy_into(staging / "results.md", temporary);
  fs::rename(temporary, out / "results.md");
}

}  // namespace

void ReportOptions::validate() const {
  if (out.empty()) throw InputError("--out", "must name the report directory");
  if (budget && (*budget < 1 || *budget > 100000)) {
    throw InputError("--budget", std::to_string(*budget) + " is outside [1, 100000]");
  }
  if (workers < 1 || workers > 64) {
    throw InputError("--workers", std::to_string(workers) + " is outside [1, 64]");
  }
  if (threads_per_worker < 1 || threads_per_worker > 256) {
    throw InputError("--threads", std::to_string(threads_per_worker) + " is outside [1, 256]");
  }
  require_in_range("--timeout-s", timeout_s, 1.0, 1.0e6);
}

ReportSummary run_report(const ReportOptions& o) {
  o.validate();
  const auto started = Clock::now();
  const auto deadline = started + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(o.timeout_s));
  const ReportPlan plan = load_report_plan(o.plan_path);
  const std::string template_text = read_text(o.template_path);
  {
    std::map<std::string, std::string> empty;
    for (const auto& name : report_block_names()) empty[name] = "";
    fill_template(
        template_text, empty, [](const std::string&) { return std::string(); }, o.template_path);
    check_value_placeholders(template_text, plan, o.template_path);
  }
  const std::string binary = o.tcopt_binary.empty() ? current_executable() : o.tcopt_binary;
  // Taken before anything runs: the numbers are those of the tree as it is now.
  const std::string generated = utc_now_text();
  const std::string source = source_revision(fs::path(o.plan_path).parent_path());

  // Everything is made here first; the report directory is touched only at the end.
  const fs::path staging = fs::temp_directory_path() / ("tcopt-report-" + std::to_string(getpid()) +
                                                        "-" + std::to_string(std::time(nullptr)));
  fs::remove_all(staging);
  fs::create_directories(staging / "figures");
  const std::vector<RunningCase> running = stage_cases(plan, o.budget, staging);
  std::vector<ConditionStudyRun> studies;
  for (const ConditionStudyPlan& study : plan.condition_studies) {
    studies.emplace_back(study, o.budget, staging);
  }
  const LocalServiceOptions lo = embedded_service(o, binary);

  // Powell asks for one point at a time, so the cases run side by side to keep every
  // worker busy, as a campaign's optimisations do (the same code); the coordinator queues
  // their jobs and serves them in turn. The condition studies' optimisations run with the
  // cases' (they follow them in the list).
  std::vector<ReportOptimisation> optimisations;
  const BestKnownOptima* best_known = plan.best_known ? &*plan.best_known : nullptr;
  for (const RunningCase& rc : running) {
    optimisations.push_back({rc.case_file, rc.directory, best_known});
  }
  for (const ConditionStudyRun& study : studies) {
    for (const ReportOptimisation& t : study.optimisations()) optimisations.push_back(t);
  }
  std::vector<std::string> optimisation_errors;
  std::atomic<bool> optimised{false};
  // Declared before the service: should the report stop early, the service is stopped first,
  // so the optimisations' requests fail (within their request timeout) and this thread ends.
  std::jthread optimiser;
  LocalService service(lo);
  optimiser = std::jthread([&, endpoint = service.api_endpoint()] {
    try {
      optimisation_errors = run_report_optimisations(optimisations, endpoint);
    } catch (const std::exception& e) {
      optimisation_errors.assign(optimisations.size(), e.what());
    }
    optimised = true;
  });

  // The reference curves are simulated here meanwhile (a few runs, one at a time).
  const auto references_started = Clock::now();
  std::vector<ReferenceRun> references = reference_runs(plan);
  evaluate_reference_runs(references);
  const double references_s = seconds_since(references_started);
  wait_for_optimisations(optimised, o, started, deadline, running, staging);
  optimiser.join();

  std::vector<std::string> failures;
  std::vector<CaseOutcome> outcomes = read_outcomes(running, optimisation_errors, failures);
  // A reference curve that derails is a result (its status is tabulated), not a failure.
  auto fail = [&](const std::string& what) {
    std::string message = what + "; the report in " + o.out.string() +
                          " was left as it was. The runs are kept in " + staging.string() + ":";
    for (const auto& f : failures) message += "\n  " + f;
    throw ReportFailed(message);
  };
  if (!failures.empty()) fail(std::to_string(failures.size()) + " part(s) of the report failed");

  ReportData data;
  data.plan = &plan;
  data.outcomes = outcomes;
  data.references = references;

  // Figs. 8-9: the dynamics case's initial and optimum curves along the route, simulated
  // while the other figures' data are gathered.
  std::optional<std::pair<DynamicsRun, DynamicsRun>> dynamics;
  std::size_t dynamics_index = 0;
  if (!plan.dynamics_case.empty()) {
    for (std::size_t i = 0; i < plan.cases.size(); ++i) {
      if (plan.cases[i].name == plan.dynamics_case) dynamics_index = i;
    }
    const RunningCase& rc = running[dynamics_index];
    dynamics.emplace(
        start_dynamics_run(rc, "initial", outcomes[dynamics_index].initial.coefficients),
        start_dynamics_run(rc, "optimum", outcomes[dynamics_index].optimum.coefficients));
  }
  const fs::path figures = staging / "figures";
  FigureBatch batch;  // drawn together once every part has its data
  queue_search_figures(plan, running, figures, batch, data);
  queue_shapes_figure(plan, running, outcomes, staging, batch, data, failures);
  if (dynamics)
    queue_dynamics_figures(plan, dynamics_index, *dynamics, figures, batch, data, failures);
  std::size_t first = running.size();
  for (std::size_t k = 0; k < studies.size(); ++k) {
    const std::size_t count = studies[k].optimisations().size();
    const auto at = [&](std::size_t i) {
      return optimisation_errors.begin() +
             static_cast<std::ptrdiff_t>(std::min(i, optimisation_errors.size()));
    };
    const std::vector<std::string> study_errors(at(first), at(first + count));
    first += count;
    const std::string& section = plan.condition_studies[k].section;
    data.condition_studies[section] = studies[k].finish(study_errors, batch, figures, failures);
    data.cross_tables[section] = studies[k].table();
  }
  batch.draw(failures);
  if (!failures.empty()) fail(std::to_string(failures.size()) + " part(s) of the report failed");

  const double wall_time_s = seconds_since(started);
  data.provenance = provenance(o, plan, generated, source, wall_time_s, references_s);
  const ReportValues values(data);
  const std::string report = fill_template(
      template_text, report_blocks(data),
      [&](const std::string& spec) { return values.text(spec, o.template_path); }, o.template_path);
  write_text(staging / "results.md", report);
  publish(o.out, staging, running, studies);
  fs::remove_all(staging);

  ReportSummary summary;
  summary.outcomes = std::move(outcomes);
  summary.wall_time_s = wall_time_s;
  summary.report = o.out / "results.md";
  return summary;
}

int write_report(const ReportOptions& o, std::ostream& out, std::ostream& err) {
  try {
    const auto summary = run_report(o);
    out << "report: " << summary.outcomes.size() << " case(s) in "
        << format_value(summary.wall_time_s, 4) << " s\n";
    for (const auto& c : summary.outcomes) {
      out << "  " << c.name << ": " << c.objective << ' ' << format_value(c.initial.objective)
          << " -> " << format_value(c.optimum.objective) << " ("
          << format_percent(c.improvement_percent()) << ", " << c.evaluations << " evaluations, "
          << c.termination << ")\n";
    }
    out << "  wrote " << summary.report.string() << '\n';
    return 0;
  } catch (const ReportFailed& e) {
    err << "tcopt report: refused to write the report: " << e.what() << '\n';
    return 1;
  }
}

}  // namespace tcopt::coordinator::report
