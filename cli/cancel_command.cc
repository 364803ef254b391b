// tcopt cancel: stop a campaign's queued jobs, or with --optimisation a hosted optimisation.
#include <iostream>
#include <memory>

#include "cli/client_connection.h"
#include "cli/commands.h"
#include "client/campaign_queries.h"
#include "client/optimisation_queries.h"
#include "common/util/input_error.h"

namespace tcopt::cli {

void register_cancel_command(CLI::App& app, int& exit_code) {
  struct Options {
    std::int64_t campaign = 0;
    std::int64_t optimisation = 0;
    coordinator::QueryOptions query;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("cancel",
                                 "Cancel a campaign's queued jobs (those running complete), or "
                                 "with --optimisation stop a hosted optimisation; prints the "
                                 "reply as JSON");
  auto* campaign = cmd->add_option("campaign", o->campaign, "campaign id");
  auto* optimisation =
      cmd->add_option("--optimisation", o->optimisation,
                      "a hosted optimisation's id (tcopt optimise --detach): stop it whether "
                      "queued or running; the reply names its state afterwards")
          ->excludes(campaign);
  add_query_options(cmd, o->query);
  cmd->callback([o, campaign, optimisation, &exit_code] {
    if (optimisation->count() > 0) {
      exit_code = coordinator::cancel_optimisation(o->optimisation, o->query, std::cout);
    } else if (campaign->count() > 0) {
      exit_code = coordinator::cancel_campaign(o->campaign, o->query, std::cout);
    } else {
      throw InputError("campaign", "give a campaign id or --optimisation ID");
    }
  });
}

}  // namespace tcopt::cli
