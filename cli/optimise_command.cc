// tcopt optimise: the coefficients of a case's polynomial transitions that minimise its
// objective, every evaluation going through the evaluation service.
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "cli/service_options.h"
#include "cli/service_process.h"
#include "run/optimise_case.h"

namespace tcopt::cli {

void register_optimise_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<OptimiseOptions>();
  auto* cmd = app.add_subcommand(
      "optimise",
      "Optimise the case's polynomial transitions (its \"optimisation\" section; default "
      "parallel_powell with a batch per worker, 100 evaluations, QF7) and write DIR/steps.csv, "
      "DIR/optimum.json, "
      "DIR/shapes.csv, plots and the simulations of the initial and optimum curves "
      "(DIR/initial/, DIR/optimum/); starts a local coordinator and workers unless --to is "
      "given");
  auto exit_with_parent = std::make_shared<long>(0);
  cmd->add_option("case", o->case_file, "case file (JSON)")->required();
  cmd->add_option("--out", o->out, "output directory (required unless --detach)");
  cmd->add_flag("--detach", o->detach,
                "with --to: hand the optimisation to that coordinator, print its id and return "
                "(follow it with tcopt status --optimisation ID, fetch it with tcopt results "
                "--optimisation ID --out DIR)");
  cmd->add_option("--progress-file", o->progress_file,
                  "write the run's progress (state, evaluations, budget, best) to this JSON "
                  "file after each evaluation, replaced whole each time");
  cmd->add_option("--best-known", o->best_known_file,
                  "a file of best known optima (tests/data/best-known-optima.json): optimum.json "
                  "and the result line say how far the result is from the case's");
  add_service_options(cmd, o->service, "seconds one batch of evaluations may take");
  cmd->add_flag("!--no-plot", o->plot, "do not draw the figures");
  cmd->add_flag("!--no-record", o->record,
                "do not simulate the initial and optimum curves into DIR/initial, DIR/optimum");
  cmd->add_option("--log-level", o->log_level, "trace, debug, info, warn, error, off")
      ->capture_default_str();
  // Hidden: set by the coordinator for the optimisations it hosts (coordinator/
  // hosted_optimisations.cc), so that its SIGKILL leaves no orphan search.
  cmd->add_option("--exit-with-parent", *exit_with_parent,
                  "exit when the process with this pid is no longer the parent")
      ->check(CLI::PositiveNumber)
      ->group("");
  cmd->callback([o, exit_with_parent, &exit_code] {
    setup_logging(o->log_level);
    exit_when_parent_exits(*exit_with_parent);
    exit_code = optimise_case(*o, std::cout);
  });
}

}  // namespace tcopt::cli
