// The best known optima (tests/data/best-known-optima.json) against the model and the default
// search: each recorded value is what a simulation at its coefficients gives, and the default
// method reaches the README default's within the goal of issue 28 (0.1 % in 150 evaluations).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "tests/support/run_command.h"

namespace tcopt {
namespace {

using test_support::fresh_dir;
using test_support::run_tcopt;
using test_support::source_path;

nlohmann::json read_json(const std::filesystem::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

const std::string kBestKnown = "tests/data/best-known-optima.json";

TEST(BestKnownOptima, EachRecordedValueIsTheModelsOwnAtItsCoefficients) {
  const nlohmann::json file = read_json(source_path(kBestKnown));
  ASSERT_FALSE(file["optima"].empty());
  for (const nlohmann::json& b : file["optima"]) {
    const std::string name = b["name"].get<std::string>();
    const auto dir = fresh_dir("best_known_simulate_" + name);
    std::ostringstream coefficients;
    coefficients.precision(17);
    for (const auto& c : b["coefficients"]) coefficients << ' ' << c.get<double>();
    const auto run =
        run_tcopt("simulate " + source_path(b["case"].get<std::string>()) + " --no-plot --out " +
                  dir.string() + " --coefficients" + coefficients.str());
    ASSERT_EQ(run.exit_code, 0) << run.output;
    const nlohmann::json summary = read_json(dir / "summary.json");
    EXPECT_EQ(summary["status"], "ok") << name;
    const double value = b["value"].get<double>();
    const double simulated = summary["qf"][b["objective"].get<std::string>()].get<double>();
    // The same build gives the same bits; another machine's libm may move the last digits.
    EXPECT_NEAR(simulated, value, 1e-9 * value) << name;
  }
}

TEST(BestKnownOptima, TheDefaultReachesTheSeedRoutesWithinATenthOfAPercentIn150Evaluations) {
  const auto dir = fresh_dir("best_known_default");
  nlohmann::json c = read_json(source_path("cases/paper-route.json"));
  c["optimisation"] = {{"objective", "QF7"}, {"optimiser", {{"max_evaluations", 150}}}};
  // The file's name is the case's name: the best known entry is found by it.
  std::ofstream(dir / "paper-route.json") << c.dump(1);
  const auto run = run_tcopt("optimise " + (dir / "paper-route.json").string() +
                             " --workers 2 --no-plot --no-record --best-known " +
                             source_path(kBestKnown) + " --out " + (dir / "out").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("best known"), std::string::npos) << run.output;
  const nlohmann::json optimum = read_json(dir / "out" / "optimum.json");
  const nlohmann::json& b = optimum["best_known"];
  ASSERT_TRUE(b["value"].is_number()) << b.dump();
  EXPECT_LE(optimum["evaluations"].get<int>(), 150);
  EXPECT_LE(b["gap_percent"].get<double>(), 0.1) << optimum.dump(1);
  EXPECT_NEAR(b["gap_percent"].get<double>(),
              100.0 *
                  (optimum["optimum"]["values"]["QF7"].get<double>() - b["value"].get<double>()) /
                  b["value"].get<double>(),
              1e-9);
}

TEST(BestKnownOptima, ABadFileIsRefusedBeforeAnythingRuns) {
  const auto dir = fresh_dir("best_known_bad");
  std::ofstream(dir / "bad.json") << R"({"model_version": "x", "optima": [{"name": "a"}]})";
  const auto run =
      run_tcopt("optimise " + source_path("cases/paper-route.json") + " --no-plot --best-known " +
                (dir / "bad.json").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("optima[0].objective"), std::string::npos) << run.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "steps.csv"));
  const auto missing =
      run_tcopt("optimise " + source_path("cases/paper-route.json") + " --no-plot --best-known " +
                (dir / "none.json").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find("none.json"), std::string::npos) << missing.output;
}

}  // namespace
}  // namespace tcopt
