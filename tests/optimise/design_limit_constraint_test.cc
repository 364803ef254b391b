// Design limits held as constraints of the moving penalty: the held limit's largest value
// along the candidate's curve, checked against the cant ramp's closed form; an optimisation
// that ends within the limit where the unconstrained one exceeds it; the refusal of a limit no
// shape can meet (against the circle's quasi-static balance and the mean value theorem); the
// section's parsing and refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "alignment/limit_bounds.h"
#include "common/case/case.h"
#include "common/util/input_error.h"
#include "optimise/design_limit_terms.h"
#include "optimise/optimiser.h"
#include "optimise/prepared_optimisation.h"
#include "tests/optimise/optimiser_test_support.h"

namespace tcopt::coordinator::test {
namespace {

constexpr double kL = 60.0, kR = 600.0, kH = 0.16, kV = 45.0, kTwoB = 1.5, kG = 9.80665;

/// ST 20 m - TC 60 m (seed Eq. 11) - CC 30 m, R = 600 m, H = 0.16 m, v = 45 m/s.
nlohmann::json route_case() {
  const nlohmann::json shape = {{"family", "polynomial"},
                                {"order", 9},
                                {"terms", {9, 8, 7, 6}},
                                {"coefficients", {-5.0 / 18.0, 1.25, -2.0, 7.0 / 6.0}},
                                {"tangent_at_end", true},
                                {"selected_term", 8},
                                {"lower_bounds", {-1, -3, -4, -1}},
                                {"upper_bounds", {1, 3, 1, 3}}};
  return {{"speed_mps", kV},
          {"route",
           {{"rail_head_distance_m", kTwoB},
            {"sections",
             {{{"straight", {{"length_m", 20.0}}}},
              {{"transition", {{"length_m", kL}, {"shape", shape}}}},
              {{"circle", {{"length_m", 30.0}, {"radius_m", kR}, {"cant_m", kH}}}}}}}}};
}

/// A cant gradient limit the 60 m transition can meet (its mean is H / L = 2.67 mm/m, the
/// least largest of this family about 1.46 times that) and Eq. 11 (5.83 mm/m) cannot.
nlohmann::json gradient_limits(double max_mm_per_m = 4.5) {
  return nlohmann::json::array({{{"id", "grad"},
                                 {"quantity", "cant_gradient"},
                                 {"max", max_mm_per_m},
                                 {"unit", "mm/m"},
                                 {"source", "test value"}}});
}

/// The cant ramp's largest slope from the closed form, mm/m: h = H g(l/L) with the curvature
/// shape g(u) = sum_i i (i-1) A'_i u^(i-2) (docs/track-geometry.md), so
/// dh/dl = (H / L) sum_i i (i-1) (i-2) A'_i u^(i-3). Independent of the route code.
double largest_gradient_mm_per_m(const std::vector<double>& a) {
  double largest = 0.0;
  for (int k = 0; k <= 100000; ++k) {
    const double u = k / 100000.0;
    double slope = 0.0;
    for (int j = 0; j < 4; ++j) {
      const int i = 9 - j;
      slope += i * (i - 1) * (i - 2) * a[j] * std::pow(u, i - 3);
    }
    largest = std::max(largest, std::abs(kH / kL * slope));
  }
  return largest * 1e3;
}

std::string field_rejected(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.field();
  }
  return "";
}

PreparedOptimisation prepared(const nlohmann::json& design_limits) {
  nlohmann::json c = route_case();
  c["optimisation"] = {{"objective", "QF7"}, {"design_limits", design_limits}};
  return prepare_optimisation(c, "design-limits-test");
}

TEST(DesignLimitConstraint, TheHeldValueIsTheRampsLargestSlope) {
  const PreparedOptimisation p =
      prepared({{"limits", gradient_limits()}, {"hold", {"grad"}}, {"step_m", 0.01}});
  const CoefficientValue* value = nullptr;
  for (const auto& v : p.problem.coefficient_values)
    if (v.name == "grad_max_mm_per_m") value = &v;
  ASSERT_NE(value, nullptr);
  const CoefficientConstraint& held = p.problem.coefficient_constraints.back();
  EXPECT_EQ(held.name, "grad: cant_gradient <= 4.5 mm/m");
  EXPECT_NEAR(held.scale, 1e-3, 1e-18);
  for (const std::vector<double>& x : {p.problem.initial, std::vector<double>{-0.3, -2.0}}) {
    const double closed_form = largest_gradient_mm_per_m(p.transitions->full(x));
    EXPECT_NEAR(value->function(x), closed_form, 1e-3);
    // Tightened by the feasibility tolerance (1e-4 of the unit).
    EXPECT_NEAR(held.function(x), (closed_form - 4.5 + 1e-4) * 1e-3, 1e-6);
  }
  // Eq. 11's ramp: g'(u) = 140 u^3 (1 - u)^3, largest 140/64 at mid-length.
  EXPECT_NEAR(value->function(p.problem.initial), kH / kL * 140.0 / 64.0 * 1e3, 1e-6);
}

TEST(DesignLimitConstraint, TheOptimumMeetsTheLimitTheUnconstrainedOptimumExceeds) {
  const PreparedOptimisation held = prepared({{"limits", gradient_limits()}, {"hold", {"grad"}}});
  OptimisationProblem free_problem = held.problem;
  free_problem.coefficient_constraints.pop_back();  // the held limit is the last constraint
  // The analytic "QF": squared distance of A' to a curve whose ramp is too steep (5.5 mm/m).
  const OptimisedTransitions& t = *held.transitions;
  const std::vector<double> target = t.full({-0.3, -2.0});
  const auto distance = [&t, target](const std::vector<double>& x) {
    const std::vector<double> a = t.full(x);
    double d = 0.0;
    for (std::size_t j = 0; j < a.size(); ++j) d += std::pow(a[j] - target[j], 2);
    return std::map<std::string, double>{{"QF7", d}};
  };
  OptimiserSettings s;
  s.max_evaluations = 400;
  AnalyticBatchEvaluator free_evaluator(distance), held_evaluator(distance);
  EvaluationLog free_log, held_log;
  const OptimisationResult unconstrained = optimise(free_problem, s, free_evaluator, free_log);
  const OptimisationResult constrained = optimise(held.problem, s, held_evaluator, held_log);
  ASSERT_TRUE(unconstrained.feasible) << unconstrained.message;
  ASSERT_TRUE(constrained.feasible) << constrained.message;
  const double free_slope = largest_gradient_mm_per_m(t.full(unconstrained.best.coefficients));
  const double held_slope = largest_gradient_mm_per_m(t.full(constrained.best.coefficients));
  EXPECT_GT(free_slope, 5.0);
  // The constraint is tightened by the feasibility tolerance: the optimum meets the limit
  // itself (up to the route grid's 0.01 m against the closed form's finer one).
  EXPECT_LE(held_slope, 4.5 + 1e-6);
  // The limit binds: the optimum lies on it, not inside.
  EXPECT_GT(held_slope, 4.5 - 0.05);
  EXPECT_NEAR(constrained.best.values.at("grad_max_mm_per_m"), held_slope, 1e-3);
  EXPECT_GT(constrained.best.objectives[0], unconstrained.best.objectives[0]);
  std::cout << "[measured] cant gradient held at 4.5 mm/m: largest " << free_slope << " -> "
            << held_slope << " mm/m, objective " << unconstrained.best.objectives[0] << " -> "
            << constrained.best.objectives[0] << ", evaluations " << unconstrained.evaluations
            << " -> " << constrained.evaluations << "\n";
}

// The circle's quasi-static balance: a = v^2 cos(phi) / R - g sin(phi), sin(phi) = H / 2b.
double circle_a() {
  const double phi = std::asin(kH / kTwoB);
  return kV * kV * std::cos(phi) / kR - kG * std::sin(phi);
}

TEST(DesignLimitConstraint, ALimitNoShapeCanMeetIsRefusedNamingIt) {
  const track::Route route(cases::parse_case(route_case()).route);
  // psi somewhere >= its mean over the transition, v a(L) / L (a(0) = 0 on the straight).
  const alignment::LeastMaximum psi = alignment::least_maximum(route, {1}, "psi", kV, kG, 0.01);
  EXPECT_NEAR(psi.value, kV * circle_a() / kL, 1e-9);
  EXPECT_EQ(psi.section, 1);
  // Cant deficiency is fixed by the circle: 2b a / g there.
  const alignment::LeastMaximum deficiency =
      alignment::least_maximum(route, {1}, "cant_deficiency", kV, kG, 0.01);
  EXPECT_NEAR(deficiency.value, kTwoB * circle_a() / kG, 1e-9);
  EXPECT_EQ(deficiency.section, 2);
  EXPECT_NEAR(alignment::least_maximum(route, {1}, "cant_gradient", kV, kG, 0.01).value, kH / kL,
              1e-12);

  const auto limit = [](const char* quantity, double max, const char* unit) {
    return nlohmann::json::array(
        {{{"id", "x"}, {"quantity", quantity}, {"max", max}, {"unit", unit}, {"source", "t"}}});
  };
  for (const auto& [quantity, max, unit, where] :
       {std::tuple{"psi", 0.5, "m/s^3", "optimised transition"},
        std::tuple{"cant_deficiency", 150.0, "mm", "route.sections[2]"},
        std::tuple{"cant_gradient", 2.5, "mm/m", "optimised transition"}}) {
    try {
      prepared({{"limits", limit(quantity, max, unit)}, {"hold", {"x"}}});
      ADD_FAILURE() << quantity << " was held";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "optimisation.design_limits.hold[0]");
      EXPECT_NE(std::string(e.what()).find(where), std::string::npos) << e.what();
    }
  }
  // Within reach: accepted.
  EXPECT_NO_THROW(prepared({{"limits", limit("psi", 2.0, "m/s^3")}, {"hold", {"x"}}}));
}

TEST(DesignLimitConstraint, BadSettingsAreRefusedNamingTheField) {
  const auto rejected = [](const nlohmann::json& setting) {
    return field_rejected([&] { prepared(setting); });
  };
  const std::string at = "optimisation.design_limits";
  EXPECT_EQ(rejected("grad"), at);
  EXPECT_EQ(rejected(nlohmann::json::object()), at + ".hold");
  EXPECT_EQ(rejected({{"hold", nlohmann::json::array()}}), at + ".hold");
  EXPECT_EQ(rejected({{"hold", {"ebo-cant-gradient"}}, {"holds", 1}}), at + ".holds");
  EXPECT_EQ(rejected({{"hold", {"no-such-limit"}}}), at + ".hold[0]");
  EXPECT_EQ(rejected({{"hold", {"grad", "grad"}}, {"limits", gradient_limits()}}), at + ".hold[1]");
  EXPECT_EQ(rejected({{"hold", {3}}}), at + ".hold[0]");
  EXPECT_EQ(rejected({{"hold", {"grad"}}, {"file", "limits.json"}}), at + ".file");
  EXPECT_EQ(rejected({{"hold", {"grad"}}, {"limits", gradient_limits()}, {"step_m", 0.0}}),
            at + ".step_m");
  EXPECT_EQ(rejected({{"hold", {"grad"}}, {"limits", gradient_limits()}, {"step_m", 5.0}}),
            at + ".step_m");
  // The inline set as a limits file's: an unknown key, a value without its unit or in another
  // quantity's unit, a value out of range.
  nlohmann::json bad = gradient_limits();
  bad[0]["maximum"] = 4.5;
  EXPECT_EQ(rejected({{"hold", {"grad"}}, {"limits", bad}}), at + ".limits[0].maximum");
  bad = gradient_limits();
  bad[0].erase("unit");
  EXPECT_EQ(rejected({{"hold", {"grad"}}, {"limits", bad}}), at + ".limits[0].unit");
  bad = gradient_limits();
  bad[0]["unit"] = "mm/s";
  EXPECT_EQ(rejected({{"hold", {"grad"}}, {"limits", bad}}), at + ".limits[0].unit");
  bad = gradient_limits(-1.0);
  EXPECT_EQ(rejected({{"hold", {"grad"}}, {"limits", bad}}), at + ".limits[0].max");
  bad = gradient_limits();
  bad[0]["max"] = "4.5 mm/m";
  EXPECT_EQ(rejected({{"hold", {"grad"}}, {"limits", bad}}), at + ".limits[0].max");
  // The shipped set by its ids: the ramp limit of the EBO cannot hold on a 60 m ramp of 160 mm.
  EXPECT_EQ(rejected({{"hold", {"ebo-cant-gradient"}}}), at + ".hold[0]");
  EXPECT_NO_THROW(prepared({{"hold", {"ebo-cant"}}}));
}

TEST(DesignLimitConstraint, ValueNamesCarryTheUnitAndTheCondition) {
  EXPECT_EQ(unit_token("mm/m"), "mm_per_m");
  EXPECT_EQ(unit_token("m/s^3"), "mps3");
  EXPECT_EQ(unit_token("m/s"), "mps");
  EXPECT_EQ(unit_token("mm"), "mm");
  EXPECT_EQ(unit_token("1"), "");
  // Each speed-dependent limit once per condition, a speed-free one once.
  nlohmann::json c = route_case();
  // Slow enough for psi <= 0.5 m/s^3 to be within reach on 60 m.
  c["conditions"] = {{{"name", "fast"}, {"speed_mps", 20.0}},
                     {{"name", "slow"}, {"speed_mps", 15.0}}};
  c["optimisation"] = {{"objective", "QF7"},
                       {"design_limits", {{"hold", {"literature-psi", "ebo-cant"}}}}};
  const PreparedOptimisation p = prepare_optimisation(c, "conditions");
  std::vector<std::string> names;
  for (const auto& v : p.problem.coefficient_values) names.push_back(v.name);
  EXPECT_EQ(names, (std::vector<std::string>{"literature-psi.fast_max_mps3",
                                             "literature-psi.slow_max_mps3", "ebo-cant_max_mm"}));
}

}  // namespace
}  // namespace tcopt::coordinator::test
