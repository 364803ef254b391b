// End to end through the CLI: a short route under two operating conditions, simulated into
// DIR/<condition>/ and optimised through the embedded two-worker service.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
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

nlohmann::json read(const std::filesystem::path& p) {
  std::ifstream file(p);
  EXPECT_TRUE(file) << p;
  return nlohmann::json::parse(file);
}

TEST(ConditionsCommand, SimulateWritesEveryConditionAndAConditionIsItsOwnCase) {
  const auto dir = fresh_dir("conditions_simulate");
  const auto run = run_tcopt("simulate " + source_path("tests/data/short-route-conditions.json") +
                             " --out " + dir.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  // Each condition's figure, drawn together once both runs are written.
  for (const char* condition : {"fast", "empty"}) {
    const auto png = dir / condition / "simulation.png";
    EXPECT_TRUE(std::filesystem::file_size(png) > 0) << png;
    EXPECT_NE(run.output.find("wrote " + png.string()), std::string::npos) << run.output;
  }
  const auto fast = read(dir / "fast" / "summary.json");
  const auto empty = read(dir / "empty" / "summary.json");
  EXPECT_EQ(fast["status"], "ok");
  EXPECT_EQ(empty["status"], "ok");
  // The fast condition is the loaded car at 45 m/s on this route: the single-condition case
  // of the same route gives the same QFs bit for bit.
  const auto single_dir = fresh_dir("conditions_simulate_single");
  const auto single = run_tcopt("simulate " + source_path("tests/data/short-route-optimise.json") +
                                " --no-plot --out " + single_dir.string());
  ASSERT_EQ(single.exit_code, 0) << single.output;
  EXPECT_EQ(read(single_dir / "summary.json")["qf"], fast["qf"]);
  // The empty car on wet rail at 25 m/s is another run.
  EXPECT_NE(fast["qf"]["QF7"], empty["qf"]["QF7"]);
}

TEST(ConditionsCommand, OptimiseScoresEveryConditionAndWritesTheirValues) {
  const auto dir = fresh_dir("conditions_optimise");
  const auto run = run_tcopt("optimise " + source_path("tests/data/short-route-conditions.json") +
                             " --workers 2 --no-plot --out " + dir.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const auto optimum = read(dir / "optimum.json");
  ASSERT_EQ(optimum["conditions"].size(), 2u) << optimum.dump(2);
  EXPECT_EQ(optimum["aggregate"], "weighted_sum");
  // The initial curve scores 1 (each condition normalised by its own initial value).
  EXPECT_NEAR(optimum["initial"]["objectives"][0].get<double>(), 1.0, 1e-12);
  // The optimum's objective recomputed by hand from the conditions' values.
  const auto& values = optimum["optimum"]["values"];
  double sum = 0.0, weights = 0.0;
  for (const auto& c : optimum["conditions"]) {
    const std::string name = c["name"];
    const double w = c["weight"];
    sum += w * values[name + "/QF7"].get<double>() / c["initial_values"]["QF7"].get<double>();
    weights += w;
  }
  EXPECT_NEAR(optimum["optimum"]["objectives"][0].get<double>(), sum / weights, 1e-12);
  // steps.csv carries every condition's values, named by condition.
  std::ifstream steps(dir / "steps.csv");
  std::string header;
  std::getline(steps, header);
  const auto columns = test_support::split_csv_line(header);
  for (const char* c : {"fast/QF7", "empty/QF7", "empty/a_mps2", "QF7"}) {
    EXPECT_NE(std::find(columns.begin(), columns.end(), c), columns.end()) << c << ": " << header;
  }
  for (const char* c : {"fast", "empty"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / "optimum" / c / "summary.json")) << c;
    EXPECT_TRUE(std::filesystem::exists(dir / "initial" / c / "summary.json")) << c;
  }
}

TEST(ConditionsCommand, OptimiseWithCvarWritesTheAggregateAndItsLevel) {
  nlohmann::json c = read(source_path("tests/data/short-route-conditions.json"));
  c["conditions"][1]["vehicle"] = source_path("cases/vehicles/two-axle-freight-car-empty.json");
  c["optimisation"]["aggregate"] = "cvar";
  c["optimisation"]["aggregate_level"] = 0.5;
  const auto dir = fresh_dir("conditions_cvar");
  std::ofstream(dir / "cvar.json") << c.dump();
  const auto run = run_tcopt("optimise " + (dir / "cvar.json").string() +
                             " --workers 2 --no-plot --no-record --out " + (dir / "out").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const auto optimum = read(dir / "out" / "optimum.json");
  EXPECT_EQ(optimum["aggregate"], "cvar");
  EXPECT_EQ(optimum["aggregate_level"], 0.5);
  EXPECT_EQ(optimum["common_random_numbers"], true);
  EXPECT_FALSE(optimum["common_random_numbers_reason"].get<std::string>().empty());
  EXPECT_NEAR(optimum["initial"]["objectives"][0].get<double>(), 1.0, 1e-12);
  // Shares 0.7 (fast) and 0.3 (empty), tail 0.5: the fast train alone fills it when it is the
  // worse, else the empty train's 0.3 and 0.2 of the fast train's.
  const auto& values = optimum["optimum"]["values"];
  double q[2];
  for (int k = 0; k < 2; ++k) {
    const auto& condition = optimum["conditions"][k];
    const std::string name = condition["name"];
    q[k] = values[name + "/QF7"].get<double>() / condition["initial_values"]["QF7"].get<double>();
  }
  const double expected = q[0] >= q[1] ? q[0] : (0.3 * q[1] + 0.2 * q[0]) / 0.5;
  EXPECT_NEAR(optimum["optimum"]["objectives"][0].get<double>(), expected, 1e-12);
  // Without its level the aggregate is refused, naming the field.
  c["optimisation"].erase("aggregate_level");
  std::ofstream(dir / "no-level.json") << c.dump();
  const auto refused = run_tcopt("optimise " + (dir / "no-level.json").string() +
                                 " --no-plot --out " + (dir / "refused").string());
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_NE(refused.output.find("optimisation.aggregate_level"), std::string::npos)
      << refused.output;
}

TEST(ConditionsCommand, BadConditionsExitTwoNamingTheField) {
  const std::string empty_car = source_path("cases/vehicles/two-axle-freight-car-empty.json");
  nlohmann::json c = read(source_path("tests/data/short-route-conditions.json"));
  c["conditions"][1].erase("speed_mps");
  c["conditions"][1]["vehicle"] = empty_car;
  const auto dir = fresh_dir("conditions_bad");
  std::ofstream(dir / "bad.json") << c.dump();
  auto run = run_tcopt("simulate " + (dir / "bad.json").string() + " --no-plot --out " +
                       (dir / "out").string());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("conditions[1].speed_mps"), std::string::npos) << run.output;
  c = read(source_path("tests/data/short-route-conditions.json"));
  c["conditions"][1]["vehicle"] = empty_car;
  c["optimisation"]["constraints"][0]["value"] = "a_mps2";
  std::ofstream(dir / "bad-limit.json") << c.dump();
  run = run_tcopt("optimise " + (dir / "bad-limit.json").string() + " --no-plot --out " +
                  (dir / "out").string());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("optimisation.constraints[0].value"), std::string::npos) << run.output;
}

}  // namespace
}  // namespace tcopt
