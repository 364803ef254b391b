// End to end: tcopt optimise on a short route through the embedded two-worker service, and
// its exit codes for bad input. The objective is the one the case names, a value the
// service's job evaluator returns.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/support/csv_cells.h"
#include "tests/support/png_file.h"
#include "tests/support/run_command.h"

namespace tcopt {
namespace {

using test_support::fresh_dir;
using test_support::run_tcopt;
using test_support::source_path;
constexpr auto split = test_support::split_csv_line;

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  ADD_FAILURE() << "no column " << name;
  return 0;
}

// A'_i of the seed's Eq. 11, the case's initial curve.
const std::vector<double> kEq11 = {-0.27777777777777779, 1.25, -2.0, 1.1666666666666667};

/// The figures of an optimisation with recorded runs, drawn together by two plotting processes
/// after the runs are recorded, each one reported in `output`.
void expect_figures_written(const std::filesystem::path& dir, const std::string& output) {
  for (const char* png : {"history.png", "search.png", "shapes.png", "initial/simulation.png",
                          "optimum/simulation.png"}) {
    EXPECT_TRUE(test_support::is_png(dir / png)) << png;
    EXPECT_NE(output.find("wrote " + (dir / png).string()), std::string::npos) << png;
  }
}

TEST(OptimiseCommand, ShortRouteWithTwoLocalWorkers) {
  const std::string case_file = source_path("tests/data/short-route-optimise.json");
  const std::string objective_name =
      nlohmann::json::parse(std::ifstream(case_file))["optimisation"]["objective"];
  const auto dir = fresh_dir("optimise_short");
  const auto run = run_tcopt("optimise " + case_file + " --workers 2 --out " + dir.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  expect_figures_written(dir, run.output);

  std::ifstream file(dir / "optimum.json");
  ASSERT_TRUE(file) << run.output;
  const auto optimum = nlohmann::json::parse(file);
  EXPECT_EQ(optimum["algorithm"], "powell");
  EXPECT_EQ(optimum["coefficient_names"], nlohmann::json({"A9", "A8", "A7", "A6"}));
  EXPECT_EQ(optimum["free_coefficient_names"], nlohmann::json({"A9", "A7"}));
  const int evaluations = optimum["evaluations"];
  EXPECT_GE(evaluations, 2);
  EXPECT_LE(evaluations, 6);
  // The initial point is the case's curve, reported with every A'_i highest order first.
  const auto initial = optimum["initial"]["coefficients"].get<std::vector<double>>();
  ASSERT_EQ(initial.size(), kEq11.size());
  for (std::size_t i = 0; i < kEq11.size(); ++i) EXPECT_NEAR(initial[i], kEq11[i], 1e-12);
  // Real evaluations: a usable, finite objective below the failure value, no worse at the
  // optimum.
  const double f0 = optimum["initial"]["objectives"][0];
  const double f1 = optimum["optimum"]["objectives"][0];
  EXPECT_TRUE(optimum["initial"]["usable"].get<bool>()) << optimum.dump(2);
  EXPECT_TRUE(std::isfinite(f0));
  EXPECT_GT(f0, 0.0);
  EXPECT_LT(f0, 1.0e6);
  EXPECT_DOUBLE_EQ(f0, optimum["initial"]["values"][objective_name].get<double>());
  EXPECT_LT(f1, f0);
  EXPECT_TRUE(optimum["improvement_percent"].is_number());
  EXPECT_NEAR(optimum["improvement_percent"].get<double>(), 100.0 * (f0 - f1) / f0, 1e-9);
  EXPECT_GT(optimum["wall_time_s"].get<double>(), 0.0);
  // The optimum is one curve: WSR = sum i(i-1) A'_i = 1 and tangency sum i(i-1)(i-2) A'_i = 0.
  const auto best = optimum["optimum"]["coefficients"].get<std::vector<double>>();
  ASSERT_EQ(best.size(), 4u);
  double wsr = 0.0, tangency = 0.0;
  for (std::size_t j = 0; j < 4; ++j) {
    const double i = 9.0 - static_cast<double>(j);
    wsr += i * (i - 1) * best[j];
    tangency += i * (i - 1) * (i - 2) * best[j];
  }
  EXPECT_NEAR(wsr, 1.0, 1e-9);
  EXPECT_NEAR(tangency, 0.0, 1e-8);

  // steps.csv: one row per evaluation, in order, with every A'_i and every named value.
  std::ifstream csv(dir / "steps.csv");
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  const auto header = split(line);
  const std::size_t a9 = column(header, "A9"), a6 = column(header, "A6");
  const std::size_t value = column(header, objective_name);
  const std::size_t objective = column(header, "objective_1");
  const std::size_t status = column(header, "status");
  int rows = 0;
  double lowest = INFINITY;
  while (std::getline(csv, line)) {
    const auto cells = split(line);
    ASSERT_GT(cells.size(), status) << line;
    ++rows;
    EXPECT_EQ(std::stoi(cells[0]), rows);
    EXPECT_EQ(cells[status], "ok") << line;
    EXPECT_DOUBLE_EQ(std::stod(cells[objective]), std::stod(cells[value]));
    lowest = std::min(lowest, std::stod(cells[objective]));
    if (rows == 1) {
      EXPECT_NEAR(std::stod(cells[a9]), kEq11[0], 1e-12);
      EXPECT_NEAR(std::stod(cells[a6]), kEq11[3], 1e-12);
    }
  }
  EXPECT_EQ(rows, evaluations);
  EXPECT_DOUBLE_EQ(lowest, f1);

  // The initial and the optimum curves simulated as `tcopt simulate` writes them.
  for (const auto& [sub, coefficients] :
       {std::pair{"initial", initial}, std::pair{"optimum", best}}) {
    EXPECT_GT(std::filesystem::file_size(dir / sub / "history.csv"), 0u) << sub;
    const auto summary = nlohmann::json::parse(std::ifstream(dir / sub / "summary.json"));
    EXPECT_EQ(summary["coefficients"].get<std::vector<double>>(), coefficients) << sub;
    // The same simulation as the service's: the objective QF7 bit for bit.
    EXPECT_EQ(summary["qf"]["QF7"].get<double>(), optimum[sub]["values"]["QF7"].get<double>())
        << sub;
    EXPECT_EQ(optimum[sub]["simulation"], (dir / sub).string());
  }

  // shapes.csv: every tested curve along the transition, reaching k = 1/R, h = H at l = L.
  std::ifstream shapes(dir / "shapes.csv");
  ASSERT_TRUE(std::getline(shapes, line));
  EXPECT_EQ(line, "evaluation,transition,l_m,y_m,k_1pm,h_m,ramp_slope");
  int ends = 0;
  double last_evaluation = 0.0;
  while (std::getline(shapes, line)) {
    const auto cells = split(line);
    ASSERT_EQ(cells.size(), 7u) << line;
    last_evaluation = std::stod(cells[0]);
    if (std::stod(cells[2]) == 60.0) {
      ++ends;
      // Exact up to the rounding of the WSR normalisation (free.full).
      EXPECT_NEAR(std::stod(cells[4]), 1.0 / 600.0, 1e-13 / 600.0) << line;
      EXPECT_NEAR(std::stod(cells[5]), 0.16, 1e-13 * 0.16) << line;
    }
  }
  EXPECT_EQ(ends, evaluations);
  EXPECT_EQ(last_evaluation, evaluations);
}

TEST(OptimiseCommand, CompoundRouteBothTransitionsWithSeparateCoefficients) {
  const std::string case_file = source_path("tests/data/compound-route-optimise.json");
  const auto dir = fresh_dir("optimise_compound");
  const auto run = run_tcopt("optimise " + case_file + " --workers 2 --out " + dir.string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  expect_figures_written(dir, run.output);
  const auto optimum = nlohmann::json::parse(std::ifstream(dir / "optimum.json"));
  EXPECT_EQ(optimum["coefficient_sharing"], "separate");
  EXPECT_EQ(optimum["transitions"], nlohmann::json({"route.sections[1].transition.shape",
                                                    "route.sections[3].transition.shape"}));
  EXPECT_EQ(optimum["free_coefficient_names"],
            nlohmann::json({"T1.A9", "T1.A7", "T2.A9", "T2.A7"}));
  ASSERT_EQ(optimum["coefficient_names"].size(), 8u);
  EXPECT_EQ(optimum["coefficient_names"][4], "T2.A9");
  EXPECT_TRUE(optimum["initial"]["usable"].get<bool>()) << optimum.dump(2);
  EXPECT_LE(optimum["evaluations"].get<int>(), 3);
  // Powell's first steps move one transition's curve only: the two curves differ.
  bool curves_differ = false;
  std::ifstream steps(dir / "steps.csv");
  std::string line;
  std::getline(steps, line);
  const auto header = split(line);
  const std::size_t t1 = column(header, "T1.A9"), t2 = column(header, "T2.A9");
  while (std::getline(steps, line)) {
    const auto cells = split(line);
    curves_differ = curves_differ || cells[t1] != cells[t2];
  }
  EXPECT_TRUE(curves_differ);
  // Each point went to the service as a case holding both curves: the local simulations of
  // the initial and the optimum curves give the service's QF7 bit for bit.
  for (const char* sub : {"initial", "optimum"}) {
    const auto summary = nlohmann::json::parse(std::ifstream(dir / sub / "summary.json"));
    EXPECT_EQ(summary["status"], "ok") << sub;
    EXPECT_EQ(summary["qf"]["QF7"].get<double>(), optimum[sub]["values"]["QF7"].get<double>())
        << sub;
  }
  // shapes.csv holds both transitions of every evaluation.
  std::ifstream shapes(dir / "shapes.csv");
  std::getline(shapes, line);
  std::set<std::string> transitions;
  while (std::getline(shapes, line)) transitions.insert(split(line)[1]);
  EXPECT_EQ(transitions, (std::set<std::string>{"1", "2"}));
}

TEST(OptimiseCommand, BadOptionsAndCasesExitTwo) {
  const auto dir = fresh_dir("optimise_bad");
  const std::string short_case = source_path("tests/data/short-route-optimise.json");
  const std::string out = " --out " + dir.string();

  auto run = run_tcopt("optimise " + short_case + " --workers 0" + out);
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("workers"), std::string::npos) << run.output;

  run = run_tcopt("optimise " + short_case + " --timeout-s 0" + out);
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("--timeout-s"), std::string::npos) << run.output;

  run = run_tcopt("optimise " + short_case + " --keys " + dir.string() + out);
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("--keys"), std::string::npos) << run.output;

  run = run_tcopt("optimise " + short_case);  // no --out: a usage error
  EXPECT_NE(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("--out"), std::string::npos) << run.output;

  // An invalid optimiser setting inside the case names its dotted field.
  std::ifstream in(short_case);
  auto c = nlohmann::json::parse(in);
  c["optimisation"]["optimiser"]["max_evaluations"] = 0;
  const auto bad = dir / "bad-settings.json";
  std::ofstream(bad) << c.dump();
  run = run_tcopt("optimise " + bad.string() + out);
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("optimisation.optimiser.max_evaluations"), std::string::npos)
      << run.output;

  // A curve without bounds b_i < A'_i < c_i cannot be optimised: refused, the field named.
  c = nlohmann::json::parse(std::ifstream(short_case));
  auto& shape = c["route"]["sections"][1]["transition"]["shape"];
  shape.erase("lower_bounds");
  shape.erase("upper_bounds");
  const auto unbounded = dir / "unbounded.json";
  std::ofstream(unbounded) << c.dump();
  run = run_tcopt("optimise " + unbounded.string() + out);
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("route.sections[1].transition.shape.lower_bounds"), std::string::npos)
      << run.output;

  // A route without a polynomial transition has nothing to optimise.
  c = nlohmann::json::parse(std::ifstream(short_case));
  c["route"]["sections"][1]["transition"]["shape"] = {{"family", "clothoid"}};
  const auto clothoid = dir / "clothoid.json";
  std::ofstream(clothoid) << c.dump();
  run = run_tcopt("optimise " + clothoid.string() + out);
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("polynomial"), std::string::npos) << run.output;
}

}  // namespace
}  // namespace tcopt

namespace tcopt {
namespace {

// The default method with one and with two local workers: parallel_points 0 is 2 either way,
// so the two runs are the same search, evaluation for evaluation and bit for bit, with the
// probes above their batch's bound stopped early by the workers (status bounded).
TEST(OptimiseCommand, DefaultMethodGivesTheSameRunOnOneAndTwoWorkers) {
  nlohmann::json c =
      nlohmann::json::parse(std::ifstream(source_path("tests/data/short-route-optimise.json")));
  c["optimisation"]["optimiser"] = {{"max_evaluations", 16}};  // the default algorithm
  const auto dir = fresh_dir("optimise_default_workers");
  const std::string case_file = (dir / "case.json").string();
  std::ofstream(case_file) << c.dump();
  std::string steps[2];
  for (int workers : {1, 2}) {
    const auto out = dir / ("w" + std::to_string(workers));
    const auto run = run_tcopt("optimise " + case_file + " --workers " + std::to_string(workers) +
                               " --no-plot --no-record --store " + (out / "store").string() +
                               " --out " + out.string());
    ASSERT_EQ(run.exit_code, 0) << run.output;
    const auto optimum = nlohmann::json::parse(std::ifstream(out / "optimum.json"));
    EXPECT_EQ(optimum["algorithm"], "parallel_powell");
    EXPECT_EQ(optimum["parallel_points"], 2) << workers;
    std::ifstream file(out / "steps.csv");
    std::stringstream text;
    text << file.rdbuf();
    steps[workers - 1] = text.str();
  }
  EXPECT_EQ(steps[0], steps[1]);
  EXPECT_NE(steps[0].find(",bounded,"), std::string::npos) << steps[0];
}

}  // namespace
}  // namespace tcopt

namespace tcopt {
namespace {

// "The same alignment" end to end: the optimum's circle within the tolerances of the initial
// curve's, as optimum.json and steps.csv report it.
TEST(OptimiseCommand, SameAlignmentHoldsTheOptimumToTheInitialCircle) {
  nlohmann::json c =
      nlohmann::json::parse(std::ifstream(source_path("tests/data/short-route-optimise.json")));
  c["optimisation"]["same_alignment"] = {{"end_angle_mrad", 0.1}, {"shift_mm", 10.0}};
  const auto dir = fresh_dir("optimise_same_alignment");
  const std::string case_file = (dir / "case.json").string();
  std::ofstream(case_file) << c.dump();
  const auto run = run_tcopt("optimise " + case_file + " --workers 2 --no-plot --no-record --out " +
                             (dir / "out").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const auto optimum = nlohmann::json::parse(std::ifstream(dir / "out" / "optimum.json"));
  ASSERT_TRUE(optimum["feasible"].get<bool>()) << optimum.dump(2);
  const auto& held = optimum["same_alignment"];
  EXPECT_EQ(held["tolerances"], nlohmann::json({{"end_angle_mrad", 0.1}, {"shift_mm", 10.0}}));
  ASSERT_EQ(held["initial"].size(), 1u);
  EXPECT_EQ(held["initial"][0]["transition"], "route.sections[1].transition.shape");
  // Eq. 11 turns as the clothoid does, L/(2R), on its own circle.
  EXPECT_NEAR(held["initial"][0]["end_angle_mrad"].get<double>(), 60.0 / 1200.0 * 1e3, 1e-9);
  EXPECT_GT(held["initial"][0]["shift_mm"].get<double>(), 0.0);
  const auto& initial = optimum["initial"]["values"];
  const auto& best = optimum["optimum"]["values"];
  for (const char* name :
       {"end_angle_change_mrad", "shift_change_mm", "centre_station_change_mm"}) {
    EXPECT_NEAR(initial[name].get<double>(), 0.0, 1e-9) << name;
    EXPECT_TRUE(best[name].is_number()) << name;
  }
  const double slack = 1e-4;  // the feasibility tolerance, in units of 1 mrad and 1 mm
  EXPECT_LE(std::abs(best["end_angle_change_mrad"].get<double>()), 0.1 + slack);
  EXPECT_LE(std::abs(best["shift_change_mm"].get<double>()), 10.0 + slack);
  // steps.csv has the recorded changes beside the simulation's values.
  std::ifstream steps(dir / "out" / "steps.csv");
  std::string line;
  ASSERT_TRUE(std::getline(steps, line));
  const auto header = split(line);
  const std::size_t shift = column(header, "shift_change_mm");
  ASSERT_TRUE(std::getline(steps, line));
  EXPECT_NEAR(std::stod(split(line)[shift]), 0.0, 1e-9);
}

}  // namespace
}  // namespace tcopt
