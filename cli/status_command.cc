// tcopt status: job counts of a campaign (or of the service, campaign 0), or a hosted
// optimisation's state.
#include <iostream>
#include <memory>

#include "cli/client_connection.h"
#include "cli/commands.h"
#include "client/campaign_queries.h"
#include "client/optimisation_queries.h"
#include "common/util/input_error.h"

namespace tcopt::cli {

void register_status_command(CLI::App& app, int& exit_code) {
  struct Options {
    std::int64_t campaign = 0;
    std::int64_t optimisation = 0;
    coordinator::QueryOptions query;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("status",
                                 "Print a campaign's job counts as JSON (campaign 0: "
                                 "the whole service and its workers), or with --optimisation "
                                 "where a hosted optimisation stands");
  auto* campaign = cmd->add_option("campaign", o->campaign, "campaign id");
  auto* optimisation =
      cmd->add_option("--optimisation", o->optimisation,
                      "a hosted optimisation's id (tcopt optimise --detach): its state, "
                      "evaluations of the budget, the best so far and its directory")
          ->excludes(campaign);
  add_query_options(cmd, o->query);
  cmd->callback([o, campaign, optimisation, &exit_code] {
    if (optimisation->count() > 0) {
      exit_code = coordinator::print_optimisation_status(o->optimisation, o->query, std::cout);
    } else if (campaign->count() > 0) {
      exit_code = coordinator::print_status(o->campaign, o->query, std::cout);
    } else {
      throw InputError("campaign", "give a campaign id (0: the service) or --optimisation ID");
    }
  });
}

}  // namespace tcopt::cli
