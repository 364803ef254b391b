#pragma once
// `tcopt optimise CASE.json --out DIR`: the coefficients of a case's polynomial transitions
// that minimise its objective, every evaluation going through the evaluation service.
#include <iosfwd>
#include <string>
#include <vector>

#include "client/service_session.h"

namespace tcopt::cli {

struct OptimiseOptions {
  std::string case_file;
  std::string out;                      // output directory
  coordinator::ServiceOptions service;  // embedded service or --to
  bool plot = true;                     // draw the figures
  bool record = true;                   // simulate the initial and optimum curves
  std::string log_level = "warn";
  // Hand the optimisation to the coordinator --to names and return at once with its id
  // (docs/service.md, "Hosted optimisations"); needs --to, takes no --out.
  bool detach = false;
  std::string progress_file;  // the run's progress as JSON (OptimisationRunOptions)
  // A file of best known optima (tests/data/best-known-optima.json): optimum.json says how far
  // the result is from the case's (OptimisationRunOptions::best_known).
  std::string best_known_file;
};

/// Optimises the case through the service of `o.service` (an embedded one unless --to) and
/// writes what run_optimisation writes into `o.out`; progress and the result line on `out`.
/// With `detach`, submits it to the coordinator instead and prints its id as JSON.
/// Returns the exit code (0). Throws InputError naming the option or field for bad input.
int optimise_case(const OptimiseOptions& o, std::ostream& out);

}  // namespace tcopt::cli
