// End to end: tcopt curve on the seed's route, and its exit codes for bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "tests/support/csv_cells.h"
#include "tests/support/run_command.h"

namespace tcopt {
namespace {

using test_support::fresh_dir;
using test_support::run_tcopt;
using test_support::source_path;
constexpr auto split = test_support::split_csv_line;

TEST(CurveCommand, PaperRouteEndToEnd) {
  const auto dir = fresh_dir("curve_paper");
  const auto run = run_tcopt("curve " + source_path("cases/paper-route.json") + " --out " +
                             dir.string() + " --step-m 0.5");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("EXCEEDED"), std::string::npos) << run.output;  // a = 2.31 > 1.0

  std::ifstream csv(dir / "geometry.csv");
  std::string header;
  std::getline(csv, header);
  const auto columns = split(header);
  for (const char* c :
       {"l_m", "x_m", "y_m", "z_m", "k_1pm", "h_m", "i", "a_mps2", "psi_mps3", "f_mps"}) {
    EXPECT_NE(std::find(columns.begin(), columns.end(), c), columns.end()) << c;
  }
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(csv, line);) {
    std::vector<double> r;
    for (const auto& cell : split(line)) r.push_back(std::stod(cell));
    rows.push_back(r);
  }
  ASSERT_EQ(rows.size(), 506u);  // 252.5 m / 0.5 m + 1
  const auto col = [&](const char* name) {
    return std::find(columns.begin(), columns.end(), name) - columns.begin();
  };
  const auto& last = rows.back();
  EXPECT_DOUBLE_EQ(last[col("l_m")], 252.5);
  EXPECT_NEAR(last[col("k_1pm")], 1.0 / 600, 1e-17);
  EXPECT_NEAR(last[col("h_m")], 0.16, 1e-15);
  EXPECT_NEAR(last[col("z_m")], 0.08, 1e-15);
  const double phi = std::asin(0.16 / 1.5);
  const double a_circle = 45.0 * 45.0 / 600 * std::cos(phi) - 9.80665 * std::sin(phi);
  EXPECT_NEAR(last[col("a_mps2")], a_circle, 1e-14);
  EXPECT_EQ(rows[10][col("y_m")], 0.0);  // l = 5 m, on the straight

  std::ifstream in(dir / "criteria.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_NEAR(j["maxima"]["a_mps2"]["value"].get<double>(), a_circle, 1e-14);
  // Eq. 11: max i = H/L * 140/64 at mid-curve, f = v i.
  EXPECT_NEAR(j["maxima"]["i"]["value"].get<double>(), 0.16 / 102.5 * 140 / 64, 1e-15);
  EXPECT_NEAR(j["maxima"]["f_mps"]["value"].get<double>(), 45 * 0.16 / 102.5 * 140 / 64, 1e-14);
  const auto& tc = j["transitions"][0];
  EXPECT_NEAR(tc["heading_change_rad"].get<double>(), 102.5 / 1200, 1e-15);
  EXPECT_NEAR(tc["y_seed_end_m"].get<double>(), 102.5 * 102.5 / 600 * 5 / 36, 1e-12);
  EXPECT_NEAR(tc["wsr"].get<double>(), 1.0, 1e-14);
  EXPECT_FALSE(j["all_limits_passed"].get<bool>());
  EXPECT_TRUE(std::filesystem::exists(dir / "geometry.png"));
}

TEST(CurveCommand, InvalidInputExitsWithCode2AndNamesTheField) {
  const auto dir = fresh_dir("curve_bad");
  std::ifstream in(source_path("cases/paper-route.json"));
  auto j = nlohmann::json::parse(in);
  j["route"]["sections"][1]["transition"]["shape"]["selected_term"] = 4;
  const std::string path = (dir / "bad.json").string();
  std::ofstream(path) << j.dump();
  const auto run = run_tcopt("curve " + path + " --out " + (dir / "out").string());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("route.sections[1].transition.shape.selected_term"), std::string::npos)
      << run.output;
  EXPECT_EQ(
      run_tcopt("curve " + (dir / "missing.json").string() + " --out " + dir.string()).exit_code,
      2);
  const auto step = run_tcopt("curve " + source_path("cases/paper-route.json") + " --out " +
                              dir.string() + " --step-m 0");
  EXPECT_EQ(step.exit_code, 2);
  EXPECT_NE(step.output.find("--step-m"), std::string::npos) << step.output;
  const auto tiny = run_tcopt("curve " + source_path("cases/paper-route.json") + " --out " +
                              dir.string() + " --criteria-step-m 1e-9");
  EXPECT_EQ(tiny.exit_code, 2);
  EXPECT_NE(tiny.output.find("--criteria-step-m"), std::string::npos) << tiny.output;
  const auto help = run_tcopt("curve --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.output.find("--step-m"), std::string::npos) << help.output;
}

}  // namespace
}  // namespace tcopt
