#include <algorithm>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/util/json_reader.h"
#include "tests/support/run_command.h"

namespace tcopt {
namespace {

using test_support::fresh_dir;
using test_support::run_tcopt;
using test_support::source_path;

std::string short_case(const std::filesystem::path& dir) {
  nlohmann::json j = read_json_file(source_path("cases/paper-route.json"));
  j["simulation"] = {{"end_m", 10.0}};
  const std::string path = (dir / "short.json").string();
  std::ofstream(path) << j.dump(2);
  return path;
}

TEST(SimulateCommand, WritesHistoryAndSummaryWithAllQualityFunctions) {
  const auto dir = fresh_dir("simulate_ok");
  const auto run =
      run_tcopt("simulate " + short_case(dir) + " --no-plot --out " + (dir / "out").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json s = read_json_file((dir / "out" / "summary.json").string());
  EXPECT_EQ(s["status"], "ok");
  for (int i = 1; i <= 9; ++i) EXPECT_TRUE(s["qf"].contains("QF" + std::to_string(i)));
  EXPECT_GT(s["solver"]["steps"].get<long long>(), 0);
  EXPECT_GT(s["solver"]["rhs_evaluations"].get<long long>(), 0);
  EXPECT_TRUE(s["criteria"].contains("a_mps2"));
  std::ifstream history((dir / "out" / "history.csv").string());
  std::string header;
  std::getline(history, header);
  EXPECT_EQ(header.rfind("s_m,t_s,body_y_m", 0), 0u);
  EXPECT_NE(header.find("ws1_left_p1_normal_force_n"), std::string::npos);
  int rows = 0;
  for (std::string line; std::getline(history, line);) ++rows;
  EXPECT_EQ(rows, 21);  // 0 .. 10 m every 0.5 m
}

TEST(SimulateCommand, AnyTopologyFileRunsAndHistoryNamesEveryBody) {
  // A car body on two bogie frames on four wheelsets (a test topology, not a real car).
  const auto dir = fresh_dir("simulate_topology");
  nlohmann::json j = read_json_file(source_path("cases/paper-route.json"));
  j["simulation"] = {{"end_m", 10.0}};
  j["vehicle"] = source_path("tests/data/four-axle-test-vehicle.json");
  const std::string path = (dir / "four-axle.json").string();
  std::ofstream(path) << j.dump(2);
  const auto run = run_tcopt("simulate " + path + " --no-plot --out " + (dir / "out").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json s = read_json_file((dir / "out" / "summary.json").string());
  EXPECT_EQ(s["status"], "ok");
  EXPECT_EQ(s["vehicle"]["bodies"].size(), 7u);
  EXPECT_EQ(s["vehicle"]["bodies"][1]["kind"], "bogie_frame");
  std::ifstream history((dir / "out" / "history.csv").string());
  std::string header;
  std::getline(history, header);
  EXPECT_EQ(header.rfind("s_m,t_s,body_y_m", 0), 0u);
  for (const char* column : {"bogie1_pitch_rad", "bogie2_yaw_vel_radps", "ws4_yaw_rad",
                             "track4_z_m", "ws3_spin_perturbation_radps", "bogie1_y_acc_mps2",
                             "body_accelerometer_y_mps2", "ws4_right_p1_normal_force_n"}) {
    EXPECT_NE(header.find(std::string(",") + column + ","), std::string::npos) << column;
  }
  std::string first;
  std::getline(history, first);
  const auto count = [](const std::string& line) {
    return std::count(line.begin(), line.end(), ',');
  };
  EXPECT_EQ(count(first), count(header));
}

TEST(SimulateCommand, RejectsCoefficientsOfTheWrongCount) {
  const auto dir = fresh_dir("simulate_bad");
  const auto run = run_tcopt("simulate " + short_case(dir) +
                             " --coefficients 1,2 --no-plot --out " + (dir / "out").string());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("coefficients"), std::string::npos) << run.output;
}

TEST(SimulateCommand, RejectsAnUnknownSimulationKey) {
  const auto dir = fresh_dir("simulate_key");
  nlohmann::json j = read_json_file(source_path("cases/paper-route.json"));
  j["simulation"] = {{"rtol", 1e-3}};
  const std::string path = (dir / "bad.json").string();
  std::ofstream(path) << j.dump(2);
  const auto run = run_tcopt("simulate " + path + " --no-plot --out " + (dir / "out").string());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("simulation.rtol"), std::string::npos) << run.output;
}

// Issue 17, defect 15: a run beyond the route, an absurd end or an overflowing wall-clock
// limit is refused naming the field and the allowed range (it was accepted: 0 steps, QF 0).
TEST(SimulateCommand, RefusesARunBeyondTheRouteOrAnAbsurdLimit) {
  const auto dir = fresh_dir("simulate_extent");
  const auto refused = [&](const nlohmann::json& simulation) {
    nlohmann::json j = read_json_file(source_path("cases/paper-route.json"));
    j["simulation"] = simulation;
    const std::string path = (dir / "bad.json").string();
    std::ofstream(path) << j.dump(2);
    return run_tcopt("simulate " + path + " --no-plot --out " + (dir / "out").string());
  };
  for (const double end_m : {1e308, 300.0}) {
    const auto run = refused({{"end_m", end_m}});
    EXPECT_EQ(run.exit_code, 2) << run.output;
    EXPECT_NE(run.output.find("simulation.end_m"), std::string::npos) << run.output;
    EXPECT_NE(run.output.find("beyond the route's end (252.5"), std::string::npos) << run.output;
  }
  const auto negative = refused({{"start_m", -5.0}});
  EXPECT_EQ(negative.exit_code, 2) << negative.output;
  EXPECT_NE(negative.output.find("simulation.start_m"), std::string::npos) << negative.output;
  const auto forever = refused({{"wall_clock_limit_s", 1e10}, {"end_m", 10.0}});
  EXPECT_EQ(forever.exit_code, 2) << forever.output;
  EXPECT_NE(forever.output.find("simulation.wall_clock_limit_s"), std::string::npos)
      << forever.output;
  EXPECT_NE(forever.output.find("86400"), std::string::npos) << forever.output;
  for (const long long order : {0LL, 6LL, 4294967298LL}) {  // the last wraps to 2 as an int
    const auto bad_order = refused({{"max_order", order}, {"end_m", 10.0}});
    EXPECT_EQ(bad_order.exit_code, 2) << bad_order.output;
    EXPECT_NE(bad_order.output.find("simulation.max_order"), std::string::npos) << bad_order.output;
    EXPECT_NE(bad_order.output.find("[1, 5]"), std::string::npos) << bad_order.output;
  }
  for (const char* key : {"jacobian_max_age_steps", "linear_setup_max_age_steps"}) {
    const auto too_old = refused({{key, 0}, {"end_m", 10.0}});
    EXPECT_EQ(too_old.exit_code, 2) << too_old.output;
    EXPECT_NE(too_old.output.find(std::string("simulation.") + key), std::string::npos)
        << too_old.output;
    EXPECT_NE(too_old.output.find("[1, 1000000]"), std::string::npos) << too_old.output;
  }
  const auto not_a_flag = refused({{"stability_limit_detection", 1}, {"end_m", 10.0}});
  EXPECT_EQ(not_a_flag.exit_code, 2) << not_a_flag.output;
  EXPECT_NE(not_a_flag.output.find("simulation.stability_limit_detection"), std::string::npos)
      << not_a_flag.output;
}

}  // namespace
}  // namespace tcopt
