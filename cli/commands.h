#pragma once

#include <CLI/CLI.hpp>

namespace tcopt::cli {

/// Each subcommand lives in its own file: register_X adds the subcommand and its options to
/// the app, bound to the options struct of the library function that does the work (run/,
/// client/, report/, coordinator/, worker/); its callback sets up the process (logging,
/// signals) and calls that one function, which throws InputError for bad input and returns
/// the process exit code through `exit_code`. main() only parses, dispatches and maps
/// exceptions to exit codes.
// (registration functions are declared below, one per subcommand file)
void register_contact_command(CLI::App& app, int& exit_code);
void register_critical_speed_command(CLI::App& app, int& exit_code);

/// `tcopt curve CASE.json --out DIR`: route geometry and traditional criteria.
void register_curve_command(CLI::App& app, int& exit_code);
void register_coordinator_command(CLI::App& app, int& exit_code);
void register_worker_command(CLI::App& app, int& exit_code);
void register_keys_command(CLI::App& app, int& exit_code);
void register_submit_command(CLI::App& app, int& exit_code);
void register_status_command(CLI::App& app, int& exit_code);
void register_results_command(CLI::App& app, int& exit_code);
/// `tcopt cancel CAMPAIGN` or `tcopt cancel --optimisation ID`: stop it on the coordinator.
void register_cancel_command(CLI::App& app, int& exit_code);
void register_sweep_command(CLI::App& app, int& exit_code);
/// `tcopt optimise CASE.json --out DIR`: optimise the case's polynomial transition.
void register_optimise_command(CLI::App& app, int& exit_code);
void register_campaign_command(CLI::App& app, int& exit_code);
void register_report_command(CLI::App& app, int& exit_code);

/// `tcopt simulate CASE.json [--coefficients A_n,...] [--out DIR]`: one vehicle-track run.
void register_simulate_command(CLI::App& app, int& exit_code);

}  // namespace tcopt::cli
