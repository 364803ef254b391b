// End to end: tcopt critical-speed on the seed route's two-axle car (coarse tolerance, a few
// seconds): the bracket it reports is the one its runs show, every run is classified by the
// documented rule, and bad options or a speed range without the threshold say so. The search
// itself is tested against analytic thresholds in tests/sim/critical_speed_test.cc.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/support/csv_cells.h"
#include "tests/support/run_command.h"

namespace tcopt {
namespace {

using test_support::fresh_dir;
using test_support::run_tcopt;
using test_support::source_path;

TEST(CriticalSpeedCommand, TheBracketIsTheOneItsRunsShow) {
  const auto dir = fresh_dir("critical_speed");
  const auto run = run_tcopt("critical-speed " + source_path("cases/paper-route.json") +
                             " --tolerance-mps 5 --out " + dir.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  std::ifstream json_file(dir / "critical-speed.json");
  const nlohmann::json j = nlohmann::json::parse(json_file);
  ASSERT_TRUE(j["bracketed"].get<bool>());
  const double stable = j["highest_stable_mps"].get<double>();
  const double unstable = j["lowest_unstable_mps"].get<double>();
  EXPECT_LT(stable, unstable);
  EXPECT_LE(unstable - stable, 5.0);
  EXPECT_DOUBLE_EQ(j["critical_speed_mps"].get<double>(), 0.5 * (stable + unstable));

  std::ifstream csv(dir / "runs.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "run,speed_mps,status,stable,middle_amplitude_mm,late_amplitude_mm");
  const double offset_mm = j["options"]["offset_m"].get<double>() * 1e3;
  const double fraction = j["options"]["residual_fraction"].get<double>();
  int rows = 0;
  double fastest_stable = 0.0, slowest_unstable = 1e9;
  while (std::getline(csv, line)) {
    const std::vector<std::string> cells = test_support::split_csv_line(line);
    ASSERT_EQ(cells.size(), 6u) << line;
    ++rows;
    const double speed = std::stod(cells[1]);
    const bool is_stable = cells[3] == "1";
    // The documented rule: unstable when the last third's amplitude is still at least the
    // fraction of the initial offset, or the run did not end ok.
    const bool rule_stable = cells[2] == "ok" && std::stod(cells[5]) < fraction * offset_mm;
    EXPECT_EQ(is_stable, rule_stable) << line;
    if (is_stable) fastest_stable = std::max(fastest_stable, speed);
    if (!is_stable) slowest_unstable = std::min(slowest_unstable, speed);
  }
  EXPECT_EQ(rows, j["runs"].get<int>());
  EXPECT_EQ(fastest_stable, stable);
  EXPECT_EQ(slowest_unstable, unstable);
}

TEST(CriticalSpeedCommand, NoBracketExitsThreeAndBadOptionsExitTwoNamingThem) {
  const auto dir = fresh_dir("critical_speed_bad");
  const std::string c = source_path("cases/paper-route.json");
  // Both above the two-axle car's threshold: the low speed is already unstable.
  auto run =
      run_tcopt("critical-speed " + c + " --low-mps 150 --high-mps 160 --out " + dir.string());
  EXPECT_EQ(run.exit_code, 3) << run.output;
  EXPECT_NE(run.output.find("not bracketed"), std::string::npos) << run.output;
  EXPECT_TRUE(std::filesystem::exists(dir / "runs.csv"));
  run = run_tcopt("critical-speed " + c + " --low-mps 0.1 --out " + dir.string());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("--low-mps"), std::string::npos) << run.output;
  run = run_tcopt("critical-speed " + c + " --low-mps 60 --high-mps 50 --out " + dir.string());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("--high-mps"), std::string::npos) << run.output;
  run = run_tcopt("critical-speed " + c + " --offset-m 0.5 --out " + dir.string());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("--offset-m"), std::string::npos) << run.output;
}

}  // namespace
}  // namespace tcopt
