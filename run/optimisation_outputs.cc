#include "run/optimisation_outputs.h"

#include <fstream>
#include <ostream>
#include <stdexcept>
#include <thread>

#include "alignment/alignment_files.h"
#include "common/sim/model_version.h"
#include "optimise/design_limit_terms.h"
#include "optimise/optimum_report.h"
#include "optimise/same_alignment.h"
#include "optimise/shape_table.h"
#include "run/build_info.h"
#include "run/plot_runner.h"
#include "run/simulation_output.h"

namespace tcopt::cli {
namespace {

namespace fs = std::filesystem;

/// `entry` with its free coefficients replaced by every A'_i of the curves.
coordinator::LogEntry with_full_coefficients(coordinator::LogEntry entry,
                                             const coordinator::OptimisedTransitions& t) {
  entry.coefficients = t.full(entry.coefficients);
  return entry;
}

/// Simulates the curves of free vector `x` as `tcopt simulate` writes them, into `dir`, without
/// the figure (simulation_plot()).
SimulationOutput record_curve(const PreparedOptimisation& p, cases::Case c,
                              const std::vector<double>& x, const fs::path& dir) {
  if (p.transitions->sharing() == coordinator::CoefficientSharing::kShared) {
    return write_simulation(c, p.transitions->full(x), dir, false);
  }
  // One vector per simulation cannot express separate curves: they go into the route.
  c.route = p.transitions->route_with(c.route, x);
  return write_simulation(c, {}, dir, false);
}

/// optimum.json's content (without the recorded simulations' directories).
nlohmann::json optimum_report(const PreparedOptimisation& p, const RunRecord& r,
                              const coordinator::OptimisationResult& full_result) {
  const coordinator::OptimisedTransitions& transitions = *p.transitions;
  const coordinator::OptimisationResult& result = *r.result;
  coordinator::OptimisationProblem reported = p.problem;
  reported.coefficient_names = transitions.full_names();
  nlohmann::json report =
      coordinator::optimum_json(reported, p.spec.settings, full_result, r.wall_time_s);
  report["case"] = p.parsed.name;
  report["tcopt"] = build_info_json();
  report["coefficient_sharing"] = to_string(transitions.sharing());
  nlohmann::json sections = nlohmann::json::array();
  for (const auto& t : transitions.transitions()) sections.push_back(t.path);
  report["transitions"] = sections;
  report["free_coefficient_names"] = p.problem.coefficient_names;
  report["initial"]["free_coefficients"] = result.initial.coefficients;
  report["optimum"]["free_coefficients"] = result.best.coefficients;
  if (p.spec.same_alignment) {
    // The reference of the recorded changes (values "shift_change_mm", ...).
    report["same_alignment"] =
        coordinator::same_alignment_json(transitions, p.parsed.route, *p.spec.same_alignment);
  }
  // Every design limit of the case's set (the shipped one without "design_limits") on the
  // initial curve and the optimum, held or not: what a designer checks the curve against.
  report["design_limits"] = coordinator::design_limits_json(
      transitions, p.parsed.route, coordinator::design_limit_speeds(p.parsed), p.parsed.gravity,
      p.spec.design_limits.value_or(coordinator::default_design_limit_hold()),
      result.initial.coefficients, result.best.coefficients);
  // How busy the optimisation kept the service: the workers' evaluation seconds over
  // worker slots x wall time (results from the store cost none).
  report["service"] = {{"worker_slots", r.worker_slots},
                       {"evaluate_s", r.evaluate_s},
                       {"optimisation_s", r.optimisation_s},
                       {"busy_fraction", r.evaluate_s / (r.worker_slots * r.optimisation_s)}};
  if (r.over_conditions) {
    nlohmann::json conditions = nlohmann::json::array();
    const auto& references = r.over_conditions->references();
    for (std::size_t c = 0; c < p.parsed.conditions.size(); ++c) {
      const auto& k = p.parsed.conditions[c];
      conditions.push_back({{"name", k.name},
                            {"speed_mps", k.speed},
                            {"weight", k.weight},
                            {"vehicle", p.condition_cases[c].vehicle.name},
                            {"initial_values", references[c]}});
    }
    report["conditions"] = conditions;
    report["aggregate"] = std::string(coordinator::to_string(p.aggregate.kind));
    if (coordinator::has_level(p.aggregate.kind)) report["aggregate_level"] = p.aggregate.level;
  }
  // Stated for every case, since a reader comparing candidates needs to know their differences
  // are not sampling noise (docs/optimiser.md, "Operating conditions").
  report["common_random_numbers"] = true;
  report["common_random_numbers_reason"] =
      "every candidate is simulated on the same track: each condition's irregularities (a "
      "synthetic realisation, fixed by its seed and the route's length, which the candidates "
      "share, or a measured file) are part of the case and the simulation is deterministic, so "
      "differences between candidates are the curves', not the realisations' noise";
  return report;
}

/// The initial and the optimum curves, simulated as `tcopt simulate` writes them into
/// DIR/initial/ and DIR/optimum/ (a case with conditions: each condition's runs in
/// DIR/initial/<condition>/ and DIR/optimum/<condition>/), reported on `out`; returns their
/// figures, drawn with the optimisation's.
std::vector<PlotRequest> record_curves(const PreparedOptimisation& p,
                                       const coordinator::OptimisationResult& result,
                                       const fs::path& dir, std::ostream& out) {
  std::vector<PlotRequest> plots;
  std::vector<cases::Case> recorded{p.parsed};
  std::vector<std::string> sub{""};
  if (!p.condition_cases.empty()) {
    recorded = p.condition_cases;
    sub.clear();
    for (const auto& k : p.parsed.conditions) sub.push_back(k.name);
  }
  for (std::size_t c = 0; c < recorded.size(); ++c) {
    // The two runs are independent, so they run side by side.
    SimulationOutput initial_run, best_run;
    std::thread initial_thread([&] {
      initial_run =
          record_curve(p, recorded[c], result.initial.coefficients, dir / "initial" / sub[c]);
    });
    best_run = record_curve(p, recorded[c], result.best.coefficients, dir / "optimum" / sub[c]);
    initial_thread.join();
    plots.push_back(simulation_plot(initial_run));
    plots.push_back(simulation_plot(best_run));
    const std::string label = sub[c].empty() ? "" : " (" + sub[c] + ")";
    out << "  initial curve" << label << ": ";
    print_simulation(out, recorded[c], initial_run);
    out << "  optimum curve" << label << ": ";
    print_simulation(out, recorded[c], best_run);
  }
  return plots;
}

/// The optimisation's figures: history, search, shapes, and the conditions' and the Pareto
/// front's where they apply.
std::vector<PlotRequest> optimisation_figures(const PreparedOptimisation& p, const RunRecord& r,
                                              const fs::path& dir, const std::string& steps,
                                              const std::string& shapes,
                                              const std::string& optimum) {
  std::string columns;
  for (const auto& n : p.transitions->full_names()) columns += (columns.empty() ? "" : ",") + n;
  const auto figure = [&](const std::string& figure, const std::string& png,
                          std::vector<std::string> args) {
    args.insert(args.end(), {"--out", (dir / png).string()});
    return PlotRequest{figure, std::move(args), {dir / png}};
  };
  std::vector<PlotRequest> plots = {
      figure("optimise-history", "history.png",
             {steps, "--coefficients", columns, "--feasibility-tolerance",
              std::to_string(p.spec.settings.penalty.feasibility_tolerance), "--title",
              p.parsed.name}),
      figure("optimise-search", "search.png", {shapes, "--title", p.parsed.name}),
      figure("optimise-shapes", "shapes.png", {shapes, optimum})};
  if (r.over_conditions) {
    plots.push_back(
        figure("optimise-conditions", "conditions.png",
               {steps, optimum, "--value", p.problem.objectives.front().terms.front().value_name,
                "--title", p.parsed.name}));
  }
  if (!r.result->front.empty()) {
    plots.push_back(figure("pareto-front", "pareto.png", {steps, optimum}));
  }
  return plots;
}

/// The initial and the optimum curves as IFC 4.3 alignments, DIR/initial/alignment.ifc and
/// DIR/optimum/alignment.ifc (docs/alignment-export.md), trimmed as they were simulated. A
/// failed export is reported, not thrown: it must not lose the optimisation's other outputs.
void write_alignments(const PreparedOptimisation& p, const coordinator::OptimisationResult& r,
                      const fs::path& dir, std::ostream& out) {
  for (const auto& [label, x] : {std::pair{"initial", &r.initial.coefficients},
                                 std::pair{"optimum", &r.best.coefficients}}) {
    try {
      track::RouteSpec route = p.transitions->route_with(p.parsed.route, *x);
      for (auto& section : route.sections) {
        section.shape.polynomial.out_of_range = track::OutOfRangePolicy::kTrim;
      }
      alignment::AlignmentFileOptions options;
      options.name = p.parsed.name + " (" + label + " curve)";
      options.speeds = {{"", p.parsed.speed}};
      options.landxml = options.setting_out_table = false;
      for (const auto& file :
           alignment::write_alignment_files(route, dir / label, options).written) {
        out << "  wrote " << file.string() << '\n';
      }
    } catch (const std::exception& e) {
      out << "  no " << label << " alignment.ifc: " << e.what() << '\n';
    }
  }
}

}  // namespace

OptimisationSummary write_optimisation_outputs(const PreparedOptimisation& p, const RunRecord& r,
                                               const OptimisationRunOptions& o, std::ostream& out) {
  const coordinator::OptimisedTransitions& transitions = *p.transitions;
  const coordinator::OptimisationResult& result = *r.result;
  const fs::path& dir = o.out_dir;
  const std::vector<std::string> names = transitions.full_names();

  coordinator::EvaluationLog full_log;
  std::vector<std::vector<double>> tested;
  for (const auto& e : r.log->entries()) {
    full_log.append(with_full_coefficients(e, transitions));
    tested.push_back(e.coefficients);
  }
  const std::string steps = (dir / "steps.csv").string();
  full_log.write_csv(steps, names, full_log.value_names());
  const std::string shapes = (dir / "shapes.csv").string();
  coordinator::write_shapes_csv(shapes, p.parsed.route, transitions, tested, o.shape_step_m);

  coordinator::OptimisationResult full_result = result;
  full_result.initial = with_full_coefficients(result.initial, transitions);
  full_result.best = with_full_coefficients(result.best, transitions);
  for (auto& f : full_result.front) f.coefficients = transitions.full(f.coefficients);
  nlohmann::json report = optimum_report(p, r, full_result);
  if (o.best_known) {
    std::optional<double> found;
    if (!full_result.best.failed) found = full_result.best.objectives.front();
    report["best_known"] = coordinator::best_known_json(*o.best_known, p.parsed.name,
                                                        p.problem.objectives.front().label(), found,
                                                        sim::kModelVersion);
  }

  write_alignments(p, result, dir, out);
  std::vector<PlotRequest> simulation_plots;
  if (o.record) {
    simulation_plots = record_curves(p, result, dir, out);
    report["initial"]["simulation"] = (dir / "initial").string();
    report["optimum"]["simulation"] = (dir / "optimum").string();
  }
  const std::string optimum = (dir / "optimum.json").string();
  {
    std::ofstream file(optimum);
    file << report.dump(2) << '\n';
    if (!file) throw std::runtime_error("cannot write " + optimum);
  }

  OptimisationSummary summary;
  summary.report = report;
  summary.termination = std::string(to_string(result.termination));
  summary.evaluations = result.evaluations;
  summary.initial_objective = full_result.initial.objectives.front();
  summary.best_objective = full_result.best.objectives.front();
  summary.initial_usable = !full_result.initial.failed;
  summary.best_usable = !full_result.best.failed;
  summary.wall_time_s = r.wall_time_s;

  out << "optimise: " << summary.termination << " after " << result.evaluations
      << " evaluation(s) in " << r.wall_time_s << " s; " << p.problem.objectives.front().label()
      << " " << summary.initial_objective << " -> " << summary.best_objective;
  if (report["improvement_percent"].is_number()) {
    out << " (" << report["improvement_percent"].get<double>() << " % better)";
  }
  if (full_result.initial.failed) {
    out << "\n  the initial curve's run is unusable: " << full_result.initial.message;
  }
  if (report.contains("best_known")) {
    const nlohmann::json& b = report["best_known"];
    if (b["value"].is_number()) {
      out << "\n  best known " << b["value"].get<double>();
      if (b["gap_percent"].is_number()) {
        out << ", this run " << b["gap_percent"].get<double>() << " % above it";
      }
    } else {
      out << "\n  no best known optimum to compare with: " << b["reason"].get<std::string>();
    }
  }
  out << "\n  optimum A' =";
  for (double a : full_result.best.coefficients) out << ' ' << a;
  out << "\n  wrote " << steps << ", " << shapes << ", " << optimum << '\n';
  if (o.plot) {
    std::vector<PlotRequest> plots = optimisation_figures(p, r, dir, steps, shapes, optimum);
    plots.insert(plots.end(), simulation_plots.begin(), simulation_plots.end());
    const std::vector<bool> drawn = run_plots(plots);
    for (std::size_t i = 0; i < plots.size(); ++i) {
      if (drawn[i]) out << "  wrote " << plots[i].outputs.front().string() << '\n';
    }
  }
  return summary;
}

}  // namespace tcopt::cli
