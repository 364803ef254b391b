#include "report/condition_study_run.h"

#include <fstream>

#include "common/case/case.h"
#include "common/util/csv_writer.h"
#include "common/util/json_reader.h"
#include "optimise/optimiser_json.h"
#include "report/case_outcome.h"
#include "report/report_simulation.h"

namespace tcopt::coordinator::report {
namespace fs = std::filesystem;
ConditionStudyRun::ConditionStudyRun(const ConditionStudyPlan& plan,
                                     const std::optional<int>& budget, const fs::path& staging)
    : plan_(plan), directory_(staging / "runs" / plan.name) {
  for (ConditionStudyCase& c : condition_study_cases(plan, budget)) {
    Run run;
    run.directory = directory_ / c.name;
    fs::create_directories(run.directory);
    run.case_file = run.directory / (c.name + ".json");
    std::ofstream(run.case_file) << c.content.dump(2) << '\n';
    run.c = std::move(c);
    runs_.push_back(std::move(run));
  }
}

std::vector<ReportOptimisation> ConditionStudyRun::optimisations() const {
  std::vector<ReportOptimisation> list;
  for (const Run& run : runs_) list.push_back({run.case_file, run.directory});
  return list;
}

std::string ConditionStudyRun::finish(const std::vector<std::string>& errors, FigureBatch& batch,
                                      const fs::path& figures, std::vector<std::string>& failures) {
  const std::size_t before = failures.size();
  std::vector<CaseOutcome> outcomes;
  for (std::size_t i = 0; i < runs_.size(); ++i) {
    const Run& run = runs_[i];
    const std::string where = " (outputs: " + run.directory.string() + ")";
    if (i >= errors.size() || !errors[i].empty()) {
      failures.push_back(run.c.name + ": " + (i < errors.size() ? errors[i] : "not run") + where);
      continue;
    }
    try {
      outcomes.push_back(read_case_outcome(run.directory));
    } catch (const std::exception& e) {
      failures.push_back(run.c.name + ": " + e.what() + where);
    }
  }
  if (failures.size() != before) return "";

  // Every curve under every condition: the initial curve, each condition's own optimum, the
  // mix's optimum; one simulation of the mix case each (as `tcopt simulate` of it), side by
  // side.
  const cases::Case mix = cases::parse_case(plan_.content, plan_.name);
  CrossTable table;
  table.conditions = mix.conditions;
  const auto& objective = plan_.content.at("optimisation").at("objective");
  table.value_name = objective.is_string()
                         ? objective.get<std::string>()
                         : objective.at("terms").at(0).at("value").get<std::string>();
  JsonReader section(plan_.content.at("optimisation"), "optimisation");
  table.aggregate = parse_condition_aggregate(section).value_or(AggregateRule{});
  struct Curve {
    std::string label;
    std::vector<double> coefficients;
    fs::path directory;
    std::optional<ReportSimulation> simulation;
  };
  std::vector<Curve> curves;
  curves.push_back({"initial curve", outcomes.front().initial.coefficients, {}, std::nullopt});
  for (std::size_t i = 1; i < outcomes.size(); ++i) {
    curves.push_back(
        {"optimum for " + runs_[i].c.label, outcomes[i].optimum.coefficients, {}, std::nullopt});
  }
  curves.push_back({std::string("optimum for ") + condition_study_section(plan_.section).mix_label,
                    outcomes.front().optimum.coefficients,
                    {},
                    std::nullopt});
  const fs::path case_file = runs_.front().case_file;
  for (std::size_t k = 0; k < curves.size(); ++k) {
    curves[k].directory = directory_ / "cross" / std::to_string(k);
    fs::create_directories(curves[k].directory);
    curves[k].simulation.emplace(case_file, curves[k].coefficients, curves[k].directory);
  }
  for (Curve& curve : curves) {
    // A run that derailed or failed is a result, tabulated with its status.
    const SimulationDone done = curve.simulation->wait();
    if (!done.error.empty()) {
      failures.push_back("simulation " + curve.directory.string() + ": " + done.error);
      continue;
    }
    try {
      table.rows.push_back(read_cross_row(curve.label, curve.coefficients, curve.directory,
                                          table.conditions, table.value_name));
    } catch (const std::exception& e) {
      failures.push_back(e.what());
    }
  }
  if (failures.size() != before) return "";
  const fs::path csv = directory_ / "cross-table.csv";
  write_cross_table_csv(table, csv.string());
  table_ = table;
  const std::string figure = condition_study_section(plan_.section).figure;
  batch.add(
      {"report-cross-table",
       {"--csv", csv.string(), "--value", table.value_name, "--out", (figures / figure).string()},
       {figures / figure}},
      "figure " + figure);
  return condition_study_markdown(table, plan_.name, "figures/" + figure);
}

void ConditionStudyRun::publish(const fs::path& out) const {
  for (const Run& run : runs_) {
    for (const char* file : {"steps.csv", "optimum.json"}) {
      const fs::path to = out / "results-data" / run.c.name / file;
      fs::create_directories(to.parent_path());
      fs::copy_file(run.directory / file, to, fs::copy_options::overwrite_existing);
    }
  }
  const fs::path to = out / "results-data" / plan_.name / "cross-table.csv";
  fs::create_directories(to.parent_path());
  fs::copy_file(directory_ / "cross-table.csv", to, fs::copy_options::overwrite_existing);
}

}  // namespace tcopt::coordinator::report
