// tcopt: optimisation of railway transition curves by vehicle-track dynamic simulation.
#include <exception>
#include <iostream>

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "cli/commands.h"
#include "common/sim/model_version.h"
#include "common/util/input_error.h"
#include "run/build_info.h"
#include "source_revision.h"

int main(int argc, char** argv) {
  CLI::App app{
      "tcopt: optimise railway transition-curve shapes by simulating a rail vehicle (a "
      "topology of bodies and suspension elements; the two-axle freight car by default) on "
      "flexible track"};
  // What ran: the release, the commit the sources were at, and the model version that keys
  // every stored result (a result of another model version is never reused).
  app.set_version_flag("--version", std::string("tcopt ") + TCOPT_VERSION + "\nsource " +
                                        TCOPT_SOURCE_REVISION + "\nmodel " +
                                        tcopt::sim::kModelVersion);
  tcopt::cli::set_build_info(TCOPT_VERSION, TCOPT_SOURCE_REVISION);
  app.require_subcommand(1);
  int exit_code = 0;
  // Subcommands register themselves here, one line each.
  tcopt::cli::register_contact_command(app, exit_code);
  tcopt::cli::register_curve_command(app, exit_code);
  tcopt::cli::register_simulate_command(app, exit_code);
  tcopt::cli::register_critical_speed_command(app, exit_code);
  tcopt::cli::register_coordinator_command(app, exit_code);
  tcopt::cli::register_worker_command(app, exit_code);
  tcopt::cli::register_keys_command(app, exit_code);
  tcopt::cli::register_submit_command(app, exit_code);
  tcopt::cli::register_status_command(app, exit_code);
  tcopt::cli::register_results_command(app, exit_code);
  tcopt::cli::register_cancel_command(app, exit_code);
  tcopt::cli::register_sweep_command(app, exit_code);
  tcopt::cli::register_optimise_command(app, exit_code);
  tcopt::cli::register_campaign_command(app, exit_code);
  tcopt::cli::register_report_command(app, exit_code);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const tcopt::InputError& e) {
    std::cerr << "tcopt: invalid input: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "tcopt: error: " << e.what() << '\n';
    return 1;
  }
  return exit_code;
}
