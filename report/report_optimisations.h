#pragma once
// The report's optimisations, all at once through the report's service: the mechanism of
// `tcopt campaign` (run::run_concurrently), each exactly a `tcopt optimise CASE.json --out DIR`
// run.

#include <filesystem>
#include <string>
#include <vector>

#include "optimise/best_known.h"

namespace tcopt::coordinator::report {

/// One case the report optimises: its case file (as `tcopt optimise CASE.json` reads it; the
/// stem names the case) and the directory its optimisation writes (as `--out DIR`).
struct ReportOptimisation {
  std::filesystem::path case_file;
  std::filesystem::path directory;
  /// The plan's best known optima (ReportPlan::best_known), or null.
  const BestKnownOptima* best_known = nullptr;
};

/// Runs every optimisation through the service at `api_endpoint`, all at once; each writes
/// what `tcopt optimise` writes into its directory, with what it would have printed in
/// optimise.log. Returns, per optimisation, "" or why it failed.
std::vector<std::string> run_report_optimisations(
    const std::vector<ReportOptimisation>& optimisations, const std::string& api_endpoint);

}  // namespace tcopt::coordinator::report
