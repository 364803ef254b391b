#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "report/case_outcome.h"
#include "report/condition_study.h"
#include "report/reference_runs.h"
#include "report/report_plan.h"

namespace tcopt::coordinator::report {

/// Everything the generated parts of results.md are made from.
struct ReportData {
  const ReportPlan* plan = nullptr;
  std::vector<CaseOutcome> outcomes;  ///< one per plan case, in plan order
  std::vector<ReferenceRun> references;
  /// Where the numbers come from: commit, model version, date, budget, workers, wall time.
  std::vector<std::pair<std::string, std::string>> provenance;
  /// Figure file names relative to the report (e.g. "figures/search-fig3.png") by key:
  /// "search:<case>", "shapes", "displacements", "accelerations".
  std::map<std::string, std::string> figures;
  /// Each condition study's Markdown by section name (report/condition_study.h);
  /// a section the plan does not name is absent.
  std::map<std::string, std::string> condition_studies;
  /// Each condition study's cross table by section name, for the values the text quotes.
  std::map<std::string, CrossTable> cross_tables;
};

/// Number in `digits` significant digits ("–" for NaN).
std::string format_value(double value, int digits = 5);
/// Signed percentage with one decimal ("–" when absent).
std::string format_percent(const std::optional<double>& percent);

/// The generated Markdown blocks by placeholder name: provenance, cases_table,
/// coefficients_table, case_sections, shapes_figure, dynamics_figures, published_table,
/// published_values_table, classic_qf_table, classic_criteria_table, design_limit_checks.
std::map<std::string, std::string> report_blocks(const ReportData& data);

/// The names report_blocks() fills, for checking a template before anything is run.
std::vector<std::string> report_block_names();

/// `template_text` with every {{name}} replaced by blocks[name] and every {{value:SPEC}} by
/// value(SPEC) (report/report_values.h). Throws InputError naming `template_path` for a
/// placeholder that has no block or is not closed.
std::string fill_template(const std::string& template_text,
                          const std::map<std::string, std::string>& blocks,
                          const std::function<std::string(const std::string&)>& value,
                          const std::string& template_path);

}  // namespace tcopt::coordinator::report
