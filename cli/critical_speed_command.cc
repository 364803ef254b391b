// tcopt critical-speed: the nonlinear critical speed of a case's vehicle on straight track of
// the case's track, by bisection between two speeds (docs/model.md Sec. 8).
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "run/critical_speed_study.h"

namespace tcopt::cli {

void register_critical_speed_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<CriticalSpeedStudyOptions>();
  CLI::App* cmd = app.add_subcommand(
      "critical-speed",
      "Critical speed of the case's vehicle on straight track of the case's track: bisection "
      "between --low-mps (must be stable) and --high-mps (must not be); writes "
      "DIR/critical-speed.json and DIR/runs.csv; exit 3 when the speeds do not bracket it");
  cmd->add_option("case", o->case_file, "case file (JSON): its vehicle, track and settings")
      ->required();
  cmd->add_option("--out", o->out, "output directory")->required();
  cmd->add_option("--low-mps", o->search.low_mps, "lower speed of the bracket, m/s [0.5, 200]")
      ->capture_default_str();
  cmd->add_option("--high-mps", o->search.high_mps, "upper speed of the bracket, m/s [0.5, 200]")
      ->capture_default_str();
  cmd->add_option("--tolerance-mps", o->search.tolerance_mps,
                  "stop when the bracket is narrower, m/s [0.01, 10]")
      ->capture_default_str();
  cmd->add_option("--offset-m", o->search.offset_m,
                  "initial lateral offset of the car, m (0, 0.01]")
      ->capture_default_str();
  cmd->add_option("--length-m", o->search.length_m,
                  "straight track run at each speed, m [20, 2000]")
      ->capture_default_str();
  cmd->add_option("--residual-fraction", o->search.residual_fraction,
                  "unstable when the last third's amplitude is at least this fraction of the "
                  "offset (0, 1]")
      ->capture_default_str();
  cmd->callback([o, &exit_code] { exit_code = critical_speed_study(*o, std::cout); });
}

}  // namespace tcopt::cli
