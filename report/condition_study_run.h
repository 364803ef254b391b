#pragma once
// Runs one condition study of the report (report/condition_study.h): its
// optimisations go with the seed cases' through run_report_optimisations (the campaign
// mechanism), then the cross table's simulations and its figure.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "report/condition_study.h"
#include "report/figure_batch.h"
#include "report/report_optimisations.h"

namespace tcopt::coordinator::report {

class ConditionStudyRun {
 public:
  /// Writes the section's case files under `staging`/runs/.
  ConditionStudyRun(const ConditionStudyPlan& plan, const std::optional<int>& budget,
                    const std::filesystem::path& staging);

  /// The section's optimisations (case file and output directory each), for
  /// run_report_optimisations.
  std::vector<ReportOptimisation> optimisations() const;
  /// After the optimisations ran (`errors`: one per optimisations() entry, "" when it
  /// succeeded), simulates each optimum and the initial curve under every condition, side by
  /// side, writes the cross table and queues `figures`/ the section's figure in
  /// `batch`. Appends what failed to `failures`; returns the section's Markdown ("" after a
  /// failure).
  std::string finish(const std::vector<std::string>& errors, FigureBatch& batch,
                     const std::filesystem::path& figures, std::vector<std::string>& failures);
  /// The cross table finish() made (empty before, or after a failure).
  const CrossTable& table() const { return table_; }
  /// Copies every optimisation's steps.csv and optimum.json, and the cross table, to
  /// `out`/results-data/.
  void publish(const std::filesystem::path& out) const;

 private:
  struct Run {
    ConditionStudyCase c;
    std::filesystem::path directory, case_file;
  };
  ConditionStudyPlan plan_;
  std::filesystem::path directory_;
  std::vector<Run> runs_;
  CrossTable table_;
};

}  // namespace tcopt::coordinator::report
