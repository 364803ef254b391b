#include "report/report_optimisations.h"

#include <fstream>

#include "common/case/case_file.h"
#include "run/concurrent_optimisations.h"
#include "run/optimisation_run.h"

namespace tcopt::coordinator::report {

std::vector<std::string> run_report_optimisations(const std::vector<ReportOptimisation>& cases,
                                                  const std::string& api_endpoint) {
  std::vector<std::string> errors(cases.size());
  std::vector<cli::PreparedOptimisation> prepared;
  std::vector<std::size_t> index;  // case of each prepared optimisation
  prepared.reserve(cases.size());
  for (std::size_t i = 0; i < cases.size(); ++i) {
    try {
      prepared.push_back(cli::prepare_optimisation(
          cases::read_self_contained_case(cases[i].case_file), cases[i].case_file.stem().string()));
      index.push_back(i);
    } catch (const std::exception& e) {
      errors[i] = e.what();
    }
  }
  std::vector<cli::ConcurrentOptimisation> runs;
  for (std::size_t k = 0; k < prepared.size(); ++k) {
    cli::ConcurrentOptimisation run{&prepared[k], {}};
    run.run.out_dir = cases[index[k]].directory;
    if (cases[index[k]].best_known) run.run.best_known = *cases[index[k]].best_known;
    runs.push_back(std::move(run));
  }
  ServiceSession session;
  session.endpoint = api_endpoint;
  cli::run_concurrently(runs, session, static_cast<int>(runs.size()),
                        [&](std::size_t k, cli::ConcurrentOutcome&& outcome) {
                          // What `tcopt optimise` would have printed, kept with its outputs.
                          std::ofstream(cases[index[k]].directory / "optimise.log") << outcome.text;
                          if (!outcome.ok) errors[index[k]] = outcome.status;
                        });
  return errors;
}

}  // namespace tcopt::coordinator::report
