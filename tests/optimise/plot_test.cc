// The optimisation figures draw from the files the engine writes.
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "common/case/case.h"
#include "optimise/conditions_batch_evaluator.h"
#include "optimise/optimised_transitions.h"
#include "optimise/optimum_report.h"
#include "optimise/shape_table.h"
#include "tests/optimise/optimiser_test_support.h"
#include "tests/support/png_file.h"
#include "tests/support/run_command.h"

namespace tcopt::coordinator::test {
namespace {

using test_support::is_png;

/// Runs `python3 -m tcopt_plot ARGS` from the source tree's plot/ folder; the exit code.
int run_plot(const std::vector<std::string>& args) {
  std::string command = "PYTHONPATH=";
  command += test_support::source_path("plot");
  command += " MPLBACKEND=Agg /usr/bin/python3 -m tcopt_plot ";
  for (const std::string& a : args) {
    command += ' ';
    command += a;
  }
  command += " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  char buffer[512];
  while (fgets(buffer, sizeof buffer, pipe)) std::cerr << buffer;
  return WEXITSTATUS(pclose(pipe));
}

TEST(OptimisePlots, ConditionsAreDrawnFromTheRunsFiles) {
  const auto dir = test_support::fresh_dir("optimise_plots_conditions");
  // Two conditions of the analytic problem, scored through the conditions evaluator (a cvar,
  // so that the legend names its level too).
  AnalyticBatchEvaluator fast([](const std::vector<double>& x) {
    return std::map<std::string, double>{{"QF7", 1.0 + x[0] * x[0]}};
  });
  AnalyticBatchEvaluator slow([](const std::vector<double>& x) {
    return std::map<std::string, double>{{"QF7", 2.0 + (x[0] - 1.0) * (x[0] - 1.0)}};
  });
  OptimisationProblem p = box_problem({-1.0, -1.0}, {1.0, 1.0}, {0.5, 0.5});
  p.objectives = {single_value_objective("QF7")};
  ConditionsBatchEvaluator evaluator({{"fast", 0.6}, {"slow", 0.4}},
                                     {ConditionAggregate::kCvar, 0.6}, {&fast, &slow}, p.initial);
  EvaluationLog log;
  OptimiserSettings s;
  s.algorithm = Algorithm::kPowell;
  s.max_evaluations = 30;
  const OptimisationResult r = optimise(p, s, evaluator, log);
  log.write_csv((dir / "steps.csv").string(), p.coefficient_names, log.value_names());
  nlohmann::json optimum = {{"aggregate", "cvar"},
                            {"aggregate_level", 0.6},
                            {"optimum", {{"values", r.best.values}}},
                            {"conditions", nlohmann::json::array()}};
  for (const auto& [name, weight] : {std::pair{"fast", 0.6}, std::pair{"slow", 0.4}}) {
    const std::size_t c = std::string(name) == "fast" ? 0 : 1;
    optimum["conditions"].push_back({{"name", name},
                                     {"weight", weight},
                                     {"speed_mps", 20.0},
                                     {"initial_values", evaluator.references()[c]}});
  }
  std::ofstream(dir / "optimum.json") << optimum.dump();
  EXPECT_EQ(run_plot({"optimise-conditions", (dir / "steps.csv").string(),
                      (dir / "optimum.json").string(), "--value", "QF7", "--out",
                      (dir / "conditions.png").string()}),
            0);
  EXPECT_TRUE(is_png(dir / "conditions.png"));
  // A value no condition has is refused, not drawn empty.
  EXPECT_NE(run_plot({"optimise-conditions", (dir / "steps.csv").string(),
                      (dir / "optimum.json").string(), "--value", "QF2", "--out",
                      (dir / "bad.png").string()}),
            0);
}

TEST(OptimisePlots, HistoryAndParetoFrontAreDrawn) {
  const auto dir = test_support::fresh_dir("optimise_plots");
  {
    OptimisationProblem p = bounded_quadratic_problem();
    p.initial = {3.0, 0.8};  // outside the bounds: the penalty brings it in
    AnalyticBatchEvaluator evaluator(shifted_quadratic,
                                     [](const std::vector<double>& x) { return x[1] > 0.85; });
    EvaluationLog log;
    OptimiserSettings s;
    s.algorithm = Algorithm::kPowell;
    s.max_evaluations = 250;
    optimise(p, s, evaluator, log);
    log.write_csv((dir / "steps.csv").string(), p.coefficient_names, {"f"});
  }
  EXPECT_EQ(run_plot({"optimise-history", (dir / "steps.csv").string(), "--coefficients", "x0,x1",
                      "--out", (dir / "history.png").string()}),
            0);
  EXPECT_TRUE(is_png(dir / "history.png"));
  EXPECT_NE(run_plot({"optimise-history", (dir / "steps.csv").string(), "--coefficients", "x0,nope",
                      "--out", (dir / "bad.png").string()}),
            0);
  // Several figures in one run (--next): a failing one is reported and the others are drawn.
  const auto history = [&](const char* columns, const char* png) {
    return std::vector<std::string>{
        "optimise-history",  (dir / "steps.csv").string(), "--coefficients", columns, "--out",
        (dir / png).string()};
  };
  std::vector<std::string> three = history("x0,x1", "first.png");
  for (const auto& next : {history("x0,nope", "bad.png"), history("x1", "third.png")}) {
    three.push_back("--next");
    three.insert(three.end(), next.begin(), next.end());
  }
  EXPECT_NE(run_plot(three), 0);
  EXPECT_TRUE(is_png(dir / "first.png"));
  EXPECT_TRUE(is_png(dir / "third.png"));
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.png"));

  OptimisationProblem p = box_problem({-1.0, -1.0}, {3.0, 1.0}, {0.5, 0.5});
  p.objectives = {single_value_objective("f1"), single_value_objective("f2")};
  AnalyticBatchEvaluator evaluator([](const std::vector<double>& x) {
    return std::map<std::string, double>{{"f1", x[0] * x[0] + x[1] * x[1]},
                                         {"f2", (x[0] - 2.0) * (x[0] - 2.0) + x[1] * x[1]}};
  });
  EvaluationLog log;
  OptimiserSettings s;
  s.algorithm = Algorithm::kNsga2;
  s.population_size = 8;
  s.generations = 4;
  const OptimisationResult r = optimise(p, s, evaluator, log);
  log.write_csv((dir / "pareto_steps.csv").string(), p.coefficient_names, {"f1", "f2"});
  write_optimum_json((dir / "optimum.json").string(), p, s, r, 0.1);
  EXPECT_EQ(run_plot({"pareto-front", (dir / "pareto_steps.csv").string(),
                      (dir / "optimum.json").string(), "--out", (dir / "front.png").string()}),
            0);
  EXPECT_TRUE(is_png(dir / "front.png"));
}

TEST(OptimisePlots, SearchAndShapeFiguresAreDrawnFromShapesCsv) {
  const auto dir = test_support::fresh_dir("optimise_shape_plots");
  // A seed-route-like case and a short Powell search on a target curve's distance.
  const nlohmann::json shape = {{"family", "polynomial"},
                                {"order", 9},
                                {"terms", {9, 8, 7, 6}},
                                {"coefficients", {-5.0 / 18.0, 1.25, -2.0, 7.0 / 6.0}},
                                {"tangent_at_end", true},
                                {"selected_term", 8},
                                {"lower_bounds", {-1, -3, -4, -1}},
                                {"upper_bounds", {1, 3, 1, 3}}};
  const nlohmann::json c = {
      {"speed_mps", 45.0},
      {"route",
       {{"sections",
         {{{"straight", {{"length_m", 20.0}}}},
          {{"transition", {{"length_m", 60.0}, {"shape", shape}}}},
          {{"circle", {{"length_m", 30.0}, {"radius_m", 600.0}, {"cant_m", 0.16}}}}}}}}};
  const track::RouteSpec route = cases::parse_case(c).route;
  const OptimisedTransitions t(route, CoefficientSharing::kShared);
  OptimisationProblem p = t.problem({single_value_objective("QF7")});
  const std::vector<double> target = t.full({-0.05, -1.2});
  AnalyticBatchEvaluator evaluator([&](const std::vector<double>& x) {
    const std::vector<double> a = t.full(x);
    double d = 0.0;
    for (std::size_t j = 0; j < a.size(); ++j) d += (a[j] - target[j]) * (a[j] - target[j]);
    return std::map<std::string, double>{{"QF7", d}};
  });
  EvaluationLog log;
  OptimiserSettings s;
  s.algorithm = Algorithm::kPowell;
  s.max_evaluations = 30;
  const OptimisationResult r = optimise(p, s, evaluator, log);
  std::vector<std::vector<double>> tested;
  for (const auto& e : log.entries()) tested.push_back(e.coefficients);
  const auto shapes = dir / "shapes.csv";
  write_shapes_csv(shapes.string(), route, t, tested, 0.5);
  write_optimum_json((dir / "optimum.json").string(), p, s, r, 0.1);

  EXPECT_EQ(run_plot({"optimise-search", shapes.string(), "--out", (dir / "search.png").string()}),
            0);
  EXPECT_TRUE(is_png(dir / "search.png"));
  EXPECT_GT(std::filesystem::file_size(dir / "search.png"), 10000u);
  EXPECT_EQ(run_plot({"optimise-shapes", shapes.string(), (dir / "optimum.json").string(), "--out",
                      (dir / "shapes.png").string()}),
            0);
  EXPECT_TRUE(is_png(dir / "shapes.png"));
  EXPECT_GT(std::filesystem::file_size(dir / "shapes.png"), 10000u);
  // A shapes.csv without the optimum's evaluation is refused, not drawn wrong.
  write_shapes_csv((dir / "first_only.csv").string(), route, t, {tested.front()}, 0.5);
  ASSERT_NE(r.best.evaluation, 1) << "the search must improve on its first point";
  EXPECT_NE(run_plot({"optimise-shapes", (dir / "first_only.csv").string(),
                      (dir / "optimum.json").string(), "--out", (dir / "bad.png").string()}),
            0);
}

}  // namespace
}  // namespace tcopt::coordinator::test
