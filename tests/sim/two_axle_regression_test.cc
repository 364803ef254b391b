// The two-axle car's results bit for bit: the seed route, the seed-study optima and the
// traffic mix's conditions give exactly the QFs and criteria recorded in
// tests/data/two-axle-regression.json (scripts/record-two-axle-regression.py) for the current
// model version. The first record (vehicle-sim-3) came from the model before the vehicle
// topology (the car written into the model's code), which the topology model reproduced in
// every bit; since then the record changes only with sim::kModelVersion, so a refactoring
// that moves any value, even in the last bit, fails here. (The accuracy guard bounds how far
// a deliberate change may move them.)
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/case/case.h"
#include "common/case/case_file.h"
#include "common/case/conditions.h"
#include "common/sim/evaluate.h"
#include "common/sim/model_version.h"
#include "common/util/json_reader.h"
#include "tests/support/run_command.h"

namespace tcopt::sim {
namespace {

double exact_value(const nlohmann::json& entry) {
  // The hex string is the record; the decimal beside it is for readers and must agree.
  const double v = std::strtod(entry.at("hex").get<std::string>().c_str(), nullptr);
  EXPECT_EQ(v, entry.at("value").get<double>());
  return v;
}

TEST(TwoAxleRegression, SeedRouteOptimaAndTrafficMixAreBitEqualToTheRecord) {
  const nlohmann::json data =
      read_json_file(test_support::source_path("tests/data/two-axle-regression.json"));
  ASSERT_EQ(data.at("model_version").get<std::string>(), kModelVersion)
      << "a deliberate model change records the data again in the same commit";
  int compared = 0;
  for (const nlohmann::json& run : data.at("runs")) {
    const std::string label = run.at("label").get<std::string>();
    nlohmann::json root = cases::read_self_contained_case(
        test_support::source_path(run.at("case").get<std::string>()));
    if (run.contains("condition")) {
      const std::vector<std::string> names = cases::condition_names(root);
      const std::string wanted = run.at("condition").get<std::string>();
      std::size_t index = names.size();
      for (std::size_t i = 0; i < names.size(); ++i) {
        if (names[i] == wanted) index = i;
      }
      ASSERT_LT(index, names.size()) << label;
      if (!root.contains("name")) root["name"] = "case";
      root = cases::condition_case(root, index);
    }
    const cases::Case c = cases::parse_case(root);
    const std::vector<double> coefficients = run.at("coefficients").get<std::vector<double>>();
    const Evaluation e = evaluate(c, coefficients);
    ASSERT_EQ(e.run.status, RunStatus::kOk) << label << ": " << e.run.message;
    for (int q = 0; q < kQualityFunctionCount; ++q) {
      const std::string name = quality_function_name(q);
      EXPECT_EQ(e.run.qf[q], exact_value(run.at("qf").at(name))) << label << " " << name;
      ++compared;
    }
    for (const auto& [name, value] : run.at("criteria").items()) {
      ASSERT_TRUE(e.criteria.count(name)) << label << " " << name;
      EXPECT_EQ(e.criteria.at(name), exact_value(value)) << label << " " << name;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 8 * (9 + 8));
}

TEST(TwoAxleRegression, TheTwoAxleFormatGivesTheTopologyFilesResultsBitForBit) {
  // The seed route with the car inline in the older format (as case files written before the
  // topology have it) against the same route with the topology file.
  nlohmann::json root =
      cases::read_self_contained_case(test_support::source_path("cases/paper-route.json"));
  const Evaluation topology = evaluate(cases::parse_case(root), {});
  ASSERT_EQ(topology.run.status, RunStatus::kOk) << topology.run.message;
  root["vehicle"] = read_json_file(
      test_support::source_path("tests/data/two-axle-freight-car-legacy-format.json"));
  ASSERT_TRUE(root["vehicle"].contains("semi_wheelbase_m"));
  const Evaluation legacy = evaluate(cases::parse_case(root), {});
  ASSERT_EQ(legacy.run.status, RunStatus::kOk) << legacy.run.message;
  for (int q = 0; q < kQualityFunctionCount; ++q) {
    EXPECT_EQ(legacy.run.qf[q], topology.run.qf[q]) << quality_function_name(q);
  }
  EXPECT_EQ(legacy.run.statistics.steps, topology.run.statistics.steps);
  EXPECT_EQ(legacy.criteria, topology.criteria);
}

}  // namespace
}  // namespace tcopt::sim
