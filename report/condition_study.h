#pragma once
// A condition study of the report (docs/results.md: the traffic mix, the vehicles): a case
// with operating conditions optimised as it is and once for each condition alone, and every
// one of those curves (and the initial one) simulated under every condition: what one
// train's optimum costs the others, beside the optimum of them all.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/case/conditions.h"
#include "optimise/condition_aggregate.h"
#include "report/report_plan.h"

namespace tcopt::coordinator::report {

/// One optimisation of the section.
struct ConditionStudyCase {
  std::string name;        ///< run name: the mix's, or "<mix>-only-<condition>"
  std::string label;       ///< the section's mix label or the condition's name
  nlohmann::json content;  ///< self-contained case with its optimisation section
};

/// The mix itself first, then each condition alone: cases::condition_case() with the mix's
/// optimisation section, its constraints on that condition's values kept under their plain
/// names and those on other conditions or on aggregates left out. `budget` replaces every
/// case's max_evaluations when given.
std::vector<ConditionStudyCase> condition_study_cases(const ConditionStudyPlan& plan,
                                                      const std::optional<int>& budget);

/// One curve simulated under every condition.
struct CrossRow {
  std::string label;
  std::vector<double> coefficients;  ///< every A'_i, highest order first
  std::vector<std::string> status;   ///< per condition
  std::vector<double> value;         ///< the value per condition (NaN when the run failed)
};

/// The cross table: rows are curves (the initial one first), columns the conditions.
struct CrossTable {
  std::string value_name;  ///< e.g. "QF7"
  AggregateRule aggregate;
  std::vector<cases::OperatingCondition> conditions;
  std::vector<CrossRow> rows;

  /// Row r's value in condition c over the initial curve's (row 0); NaN when either failed.
  double normalised(std::size_t r, std::size_t c) const;
  /// Row r's aggregate over the conditions (combine_conditions), NaN when a run failed.
  double aggregated(std::size_t r) const;
};

/// Reads `directory`/<condition>/summary.json of a `tcopt simulate` of the mix case. Throws
/// std::runtime_error naming the file when one is missing or lacks the value.
CrossRow read_cross_row(const std::string& label, const std::vector<double>& coefficients,
                        const std::filesystem::path& directory,
                        const std::vector<cases::OperatingCondition>& conditions,
                        const std::string& value_name);

/// The table as CSV for the figure: label, then <condition>_normalised per condition, then
/// aggregate.
void write_cross_table_csv(const CrossTable& table, const std::string& path);

/// The section's Markdown: the conditions, the cross table (raw and normalised values,
/// aggregate) and the figure.
std::string condition_study_markdown(const CrossTable& table, const std::string& mix_name,
                                     const std::string& figure);

}  // namespace tcopt::coordinator::report
