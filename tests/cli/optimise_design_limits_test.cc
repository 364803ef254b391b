// End to end: `tcopt optimise` holding a design limit of the shipped set (named through the
// case's "file" key, put in place by read_self_contained_case) on the seed route, with the
// synthetic quadratic standing in for the simulation: the unconstrained optimum exceeds the
// EBO's cant gradient, the constrained one meets it, and optimum.json says so for every limit.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "tests/support/run_command.h"

namespace tcopt {
namespace {

using test_support::fresh_dir;
using test_support::run_tcopt;
using test_support::source_path;

/// The seed route's case, its QF7 the squared distance of A' to a curve of the same family
/// whose ramp is steeper than 1 : 400 (A'9 = -0.3, A'7 = -2: 3.2 mm/m, Eq. 11's 3.4 mm/m).
nlohmann::json synthetic_seed_route() {
  nlohmann::json c = nlohmann::json::parse(std::ifstream(source_path("cases/paper-route.json")));
  c["synthetic"] = {{"problem", "quadratic"}, {"target", {-0.3, 1.2928571428571434, -2.0, 1.14}}};
  c["optimisation"] = {{"objective", "QF7"}, {"optimiser", {{"max_evaluations", 300}}}};
  return c;
}

const nlohmann::json& check_of(const nlohmann::json& checks, const std::string& id) {
  for (const auto& c : checks)
    if (c["id"] == id) return c;
  ADD_FAILURE() << "no check " << id;
  static const nlohmann::json none;
  return none;
}

nlohmann::json optimise(const std::filesystem::path& dir, const nlohmann::json& c) {
  const std::string case_file = (dir / "case.json").string();
  std::ofstream(case_file) << c.dump();
  const auto run = run_tcopt("optimise " + case_file + " --workers 2 --no-plot --no-record --out " +
                             (dir / "out").string());
  EXPECT_EQ(run.exit_code, 0) << run.output;
  return nlohmann::json::parse(std::ifstream(dir / "out" / "optimum.json"));
}

TEST(OptimiseDesignLimits, AHeldLimitHoldsWhereTheUnconstrainedOptimumExceedsIt) {
  const nlohmann::json free = optimise(fresh_dir("optimise_limits_free"), synthetic_seed_route());
  nlohmann::json c = synthetic_seed_route();
  c["optimisation"]["design_limits"] = {{"file", source_path("cases/design-limits.json")},
                                        {"hold", {"ebo-cant-gradient"}}};
  const nlohmann::json held = optimise(fresh_dir("optimise_limits_held"), c);
  ASSERT_TRUE(free["feasible"].get<bool>()) << free.dump(2);
  ASSERT_TRUE(held["feasible"].get<bool>()) << held.dump(2);

  // Without "design_limits" the shipped set is checked, nothing held.
  EXPECT_EQ(free["design_limits"]["name"], "design-limits");
  EXPECT_EQ(free["design_limits"]["held"], nlohmann::json::array());
  const auto& free_gradient = check_of(free["design_limits"]["optimum"], "ebo-cant-gradient");
  EXPECT_FALSE(free_gradient["passed"].get<bool>()) << free_gradient.dump();
  EXPECT_FALSE(free_gradient["held"].get<bool>());

  EXPECT_EQ(held["design_limits"]["held"], nlohmann::json::array({"ebo-cant-gradient"}));
  // Eq. 11 exceeds it (140/64 of the mean ramp H/L), the optimum meets it.
  const auto& initial = check_of(held["design_limits"]["initial"], "ebo-cant-gradient");
  EXPECT_NEAR(initial["maximum"].get<double>(), 160.0 / 102.5 * 140.0 / 64.0, 1e-4);
  EXPECT_FALSE(initial["passed"].get<bool>());
  EXPECT_NEAR(initial["least_possible"].get<double>(), 160.0 / 102.5, 1e-9);
  const auto& optimum = check_of(held["design_limits"]["optimum"], "ebo-cant-gradient");
  EXPECT_TRUE(optimum["held"].get<bool>());
  // The constraint is tightened by the feasibility tolerance: the limit itself holds.
  EXPECT_LE(optimum["maximum"].get<double>(), 2.5);
  EXPECT_TRUE(optimum["passed"].get<bool>());
  EXPECT_GT(optimum["maximum"].get<double>(), 2.4);  // it binds
  EXPECT_NEAR(optimum["margin"].get<double>(), 2.5 - optimum["maximum"].get<double>(), 1e-12);
  EXPECT_NEAR(held["optimum"]["values"]["ebo-cant-gradient_max_mm_per_m"].get<double>(),
              optimum["maximum"].get<double>(), 1e-9);
  // The circle's cant deficiency is the same on every curve: no shape changes it.
  for (const auto* report : {&free, &held}) {
    const auto& limits = (*report)["design_limits"];
    const auto& deficiency = check_of(limits["optimum"], "fra-cant-deficiency");
    EXPECT_FALSE(deficiency["passed"].get<bool>());
    EXPECT_NEAR(deficiency["maximum"].get<double>(),
                check_of(limits["initial"], "fra-cant-deficiency")["least_possible"].get<double>(),
                1e-9);
  }
  EXPECT_GT(held["optimum"]["objectives"][0].get<double>(),
            free["optimum"]["objectives"][0].get<double>());
}

}  // namespace
}  // namespace tcopt
