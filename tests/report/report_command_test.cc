// tcopt report end to end on a short route with a small budget: the report, its figures and
// data exist and agree with each other; a failed case leaves an existing report untouched.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include <gtest/gtest.h>

#include "common/util/json_reader.h"
#include "tests/support/csv_cells.h"
#include "tests/support/png_file.h"
#include "tests/support/run_command.h"

namespace tcopt {
namespace {

namespace fs = std::filesystem;
using test_support::fresh_dir;
using test_support::run_tcopt;
using test_support::source_path;

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool is_png(const fs::path& p) {
  return fs::exists(p) && fs::file_size(p) > 1000 && test_support::is_png(p);
}

std::string percent_text(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%+.1f %%", v);
  return buffer;
}

TEST(ReportCommand, SmokeRunWritesConsistentTablesFiguresAndData) {
  const fs::path out = fresh_dir("report_smoke");
  const auto run = run_tcopt("report --out " + out.string() + " --plan " +
                             source_path("tests/data/report-smoke/plan.json") + " --template " +
                             source_path("tests/data/report-smoke/template.md") + " --budget 5 --workers 2");
  ASSERT_EQ(run.exit_code, 0) << run.output;

  const nlohmann::json optimum =
      read_json_file((out / "results-data/smoke-qf2/optimum.json").string());
  const double f0 = optimum["initial"]["objectives"][0].get<double>();
  const double f1 = optimum["optimum"]["objectives"][0].get<double>();
  // The reported optimum is the best usable point of the search's own record.
  {
    std::ifstream steps((out / "results-data/smoke-qf2/steps.csv").string());
    std::string line;
    std::getline(steps, line);
    const std::vector<std::string> header = test_support::split_csv_line(line);
    const auto column = [&](const std::string& name) {
      return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) -
                                      header.begin());
    };
    const std::size_t objective = column("objective_1"), status = column("status"),
                      evaluation = column("evaluation");
    ASSERT_LT(status, header.size());
    double best = 1e300;
    int best_evaluation = 0, rows = 0;
    while (std::getline(steps, line)) {
      const std::vector<std::string> cells = test_support::split_csv_line(line);
      ++rows;
      if (cells[status] != "ok") continue;
      if (std::stod(cells[objective]) < best) {
        best = std::stod(cells[objective]);
        best_evaluation = std::stoi(cells[evaluation]);
      }
    }
    EXPECT_GE(rows, 2);
    EXPECT_EQ(f1, best);
    EXPECT_EQ(optimum["optimum"]["evaluation"].get<int>(), best_evaluation);
  }
  EXPECT_LE(optimum["evaluations"].get<int>(), 5);
  EXPECT_TRUE(optimum["initial"]["usable"].get<bool>());
  // QF2 of the initial curve is a mean of squared creepages: positive and small.
  EXPECT_GT(f0, 0.0);
  EXPECT_LT(f0, 1.0);

  const std::string md = read_all(out / "results.md");
  EXPECT_EQ(md.find("{{"), std::string::npos);
  EXPECT_NE(md.find("`smoke-qf2`"), std::string::npos);
  EXPECT_NE(md.find(percent_text(100.0 * (f0 - f1) / f0)), std::string::npos)
      << "improvement " << percent_text(100.0 * (f0 - f1) / f0) << " not in the report";
  EXPECT_NE(md.find("seed Fig. 5 set"), std::string::npos);
  EXPECT_NE(md.find("| clothoid |"), std::string::npos);
  EXPECT_NE(md.find("| seed_eq11 |"), std::string::npos);
  EXPECT_NE(md.find("budget"), std::string::npos);
  // The text's numbers are the run's: the improvement from optimum.json, the best classic
  // family's QF7 from the classic table, the speed from the case.
  {
    char improvement[64];
    std::snprintf(improvement, sizeof improvement, "Improvement %.3f %%", 100.0 * (f0 - f1) / f0);
    EXPECT_NE(md.find(improvement), std::string::npos) << improvement << " not in the text";
    EXPECT_NE(md.find("evaluations at v = 45 m/s"), std::string::npos);
    const std::size_t at = md.find("the best classic family on QF7 is ");
    ASSERT_NE(at, std::string::npos);
    const std::string family = md.substr(at + 34, md.find(' ', at + 34) - at - 34);
    EXPECT_TRUE(family == "clothoid" || family == "seed_eq11") << family;
    EXPECT_NE(md.find("| " + family + " |"), std::string::npos);
  }
  for (const char* f : {"search-smoke-qf2.png", "fig7-shapes.png", "fig8-displacements.png",
                        "fig9-accelerations.png"}) {
    EXPECT_TRUE(is_png(out / "figures" / f)) << f;
    EXPECT_NE(md.find(std::string("figures/") + f), std::string::npos) << f;
  }
  // The traffic-mix section: the mix and each condition alone, every curve under every
  // condition; the initial curve's row is 1 in every normalised column.
  EXPECT_TRUE(is_png(out / "figures" / "traffic-mix.png"));
  EXPECT_NE(md.find("figures/traffic-mix.png"), std::string::npos);
  EXPECT_NE(md.find("| optimum for the traffic mix |"), std::string::npos);
  for (const char* c : {"fast", "empty"}) {
    EXPECT_NE(md.find(std::string("| optimum for ") + c + " |"), std::string::npos) << c;
    EXPECT_TRUE(fs::exists(out / "results-data" / (std::string("smoke-traffic-only-") + c) /
                           "optimum.json"))
        << c;
  }
  {
    std::ifstream cross((out / "results-data/smoke-traffic/cross-table.csv").string());
    std::string line;
    std::getline(cross, line);
    EXPECT_EQ(line, "label,fast_normalised,empty_normalised,aggregate");
    std::getline(cross, line);
    EXPECT_EQ(line, "initial curve,1,1,1");
    int rows = 1;
    while (std::getline(cross, line)) ++rows;
    EXPECT_EQ(rows, 4);  // initial, two single-condition optima, the mix's optimum
  }
  const nlohmann::json mix =
      read_json_file((out / "results-data/smoke-traffic/optimum.json").string());
  EXPECT_EQ(mix["conditions"].size(), 2u);
  // The steps file holds every evaluation, the initial one first.
  const std::string steps = read_all(out / "results-data/smoke-qf2/steps.csv");
  EXPECT_EQ(std::count(steps.begin(), steps.end(), '\n'), 1 + optimum["evaluations"].get<int>());
}

TEST(ReportCommand, RefusesToOverwriteWhenACaseFails) {
  const fs::path out = fresh_dir("report_refuse");
  fs::create_directories(out / "figures");
  std::ofstream(out / "results.md") << "the previous report\n";
  std::ofstream(out / "figures" / "fig7-shapes.png") << "previous figure";
  const auto run =
      run_tcopt("report --out " + out.string() + " --plan " +
                source_path("tests/data/report-smoke/plan-unusable.json") + " --template " +
                source_path("tests/data/report-smoke/template.md") + " --budget 2 --workers 2");
  EXPECT_EQ(run.exit_code, 1) << run.output;
  EXPECT_NE(run.output.find("refused"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("smoke-unusable"), std::string::npos) << run.output;
  EXPECT_EQ(run.output.find("smoke-qf2:"), std::string::npos) << "the good case was blamed";
  EXPECT_EQ(read_all(out / "results.md"), "the previous report\n");
  EXPECT_EQ(read_all(out / "figures" / "fig7-shapes.png"), "previous figure");
  EXPECT_FALSE(fs::exists(out / "results-data"));
  // The failed runs are kept for inspection where the message says; the test removes them.
  const auto kept = run.output.find("kept in ");
  ASSERT_NE(kept, std::string::npos) << run.output;
  const auto end = run.output.find(':', kept);
  const fs::path staging = run.output.substr(kept + 8, end - kept - 8);
  EXPECT_TRUE(fs::exists(staging / "runs" / "smoke-unusable" / "optimise.log")) << staging;
  fs::remove_all(staging);
}

TEST(ReportCommand, BadOptionsAreUsageErrors) {
  const fs::path out = fresh_dir("report_bad_options");
  const auto budget = run_tcopt("report --out " + out.string() + " --budget 0");
  EXPECT_EQ(budget.exit_code, 2) << budget.output;
  EXPECT_NE(budget.output.find("--budget"), std::string::npos) << budget.output;
  const auto plan =
      run_tcopt("report --out " + out.string() + " --plan " + (out / "none.json").string());
  EXPECT_EQ(plan.exit_code, 2) << plan.output;
  EXPECT_FALSE(fs::exists(out / "results.md"));
}

}  // namespace
}  // namespace tcopt
