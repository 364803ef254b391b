// "The same alignment": an optimised transition held to the initial curve's circle (end
// angle, shift, centre station), checked against a plain Simpson integration of the curve's
// heading; the setting's parsing and refusals.
#include "optimise/same_alignment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "common/case/case.h"
#include "common/track/polynomial_transition.h"
#include "common/util/input_error.h"
#include "common/util/json_reader.h"
#include "optimise/optimiser_json.h"
#include "optimise/prepared_optimisation.h"
#include "tests/optimise/optimiser_test_support.h"

namespace tcopt::coordinator::test {
namespace {

constexpr double kL = 60.0, kR = 600.0;
const std::vector<double> kEq11 = {-5.0 / 18.0, 1.25, -2.0, 7.0 / 6.0};

nlohmann::json eq11_shape() {
  return {{"family", "polynomial"},
          {"order", 9},
          {"terms", {9, 8, 7, 6}},
          {"coefficients", kEq11},
          {"tangent_at_end", true},
          {"selected_term", 8},
          {"lower_bounds", {-1, -3, -4, -1}},
          {"upper_bounds", {1, 3, 1, 3}}};
}

/// ST 20 m - TC 60 m - CC 30 m, R = 600 m, H = 0.16 m.
nlohmann::json route_case() {
  return {{"speed_mps", 45.0},
          {"route",
           {{"sections",
             {{{"straight", {{"length_m", 20.0}}}},
              {{"transition", {{"length_m", kL}, {"shape", eq11_shape()}}}},
              {{"circle", {{"length_m", 30.0}, {"radius_m", kR}, {"cant_m", 0.16}}}}}}}}};
}

/// The circle of a curve with A'_9..A'_6 `a` (untrimmed), from its heading
/// theta(l) = (L/R) sum_i i A'_i (l/L)^(i-1) by Simpson's rule: independent of the route.
struct Reference {
  double end_angle, shift, centre_station;
};
Reference simpson(const std::vector<double>& a) {
  const auto theta = [&](double l) {
    double G = 0.0;
    for (int j = 0; j < 4; ++j) G += (9 - j) * a[j] * std::pow(l / kL, 8 - j);
    return kL / kR * G;
  };
  const int n = 20000;
  double x = 0.0, y = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    x += w * std::cos(theta(kL * i / n));
    y += w * std::sin(theta(kL * i / n));
  }
  x *= kL / n / 3.0;
  y *= kL / n / 3.0;
  const double end = theta(kL);
  return {end, y - kR * (1 - std::cos(end)), x - kR * std::sin(end)};
}

bool untrimmed(const std::vector<double>& a) {
  track::PolynomialSpec spec = cases::parse_case(route_case()).route.sections[1].shape.polynomial;
  spec.coefficients = a;
  return track::PolynomialTransition(spec, "test").trimmed().empty();
}

double value_of(const SameAlignmentTerms& terms, const std::string& name,
                const std::vector<double>& x) {
  for (const auto& v : terms.values)
    if (v.name == name) return v.function(x);
  ADD_FAILURE() << "no value " << name;
  return NAN;
}

double constraint_of(const SameAlignmentTerms& terms, const std::string& name,
                     const std::vector<double>& x) {
  for (const auto& k : terms.constraints)
    if (k.name == name) return k.function(x);
  ADD_FAILURE() << "no constraint " << name;
  return NAN;
}

std::string field_rejected(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.field();
  }
  return "";
}

TEST(SameAlignment, TheInitialCurveHasNoViolationAndNoChange) {
  const track::RouteSpec route = cases::parse_case(route_case()).route;
  const OptimisedTransitions t(route, CoefficientSharing::kShared);
  OptimisationProblem p = t.problem({single_value_objective("QF7")});
  // The start is the case's curve through the free coefficients (its A'_i solved again), so
  // it measures the same to rounding; any tolerance > 0 then leaves no violation at all.
  const SameAlignmentTerms exact = same_alignment(t, route, {0.0, 0.0, 0.0}, "same_alignment");
  EXPECT_EQ(exact.constraints.size(), 6u);
  ASSERT_EQ(exact.values.size(), 3u);
  for (const auto& v : exact.values) EXPECT_NEAR(v.function(p.initial), 0.0, 1e-9) << v.name;
  p.coefficient_constraints = exact.constraints;
  EXPECT_LE(measure_violation(p, p.initial, Evaluation{}).largest, 1e-9);
  p.coefficient_constraints =
      same_alignment(t, route, {1e-6, 1e-6, 1e-6}, "same_alignment").constraints;
  EXPECT_EQ(measure_violation(p, p.initial, Evaluation{}).largest, 0.0);
  // Its reference is Eq. 11's circle.
  const Reference eq11 = simpson(kEq11);
  const auto initial = initial_alignments(t, route);
  ASSERT_EQ(initial.size(), 1u);
  EXPECT_NEAR(initial[0].end_angle, kL / (2 * kR), 1e-15);
  EXPECT_NEAR(initial[0].shift, eq11.shift, 1e-10);
  EXPECT_NEAR(initial[0].centre_station, eq11.centre_station, 1e-9);
}

TEST(SameAlignment, ACurveTurningLessViolatesByHowMuchLess) {
  const track::RouteSpec route = cases::parse_case(route_case()).route;
  const OptimisedTransitions t(route, CoefficientSharing::kShared);
  const SameAlignmentTerms terms =
      same_alignment(t, route, {1e-4, 0.01, std::nullopt}, "same_alignment");
  EXPECT_EQ(terms.constraints.size(), 4u);
  const std::vector<double> x = {-0.3, -2.0};  // G(1) = 0.483: 3.4 % less than Eq. 11
  ASSERT_TRUE(untrimmed(t.full(x)));
  const Reference initial = simpson(kEq11), less = simpson(t.full(x));
  ASSERT_LT(less.end_angle, initial.end_angle - 1e-3);
  EXPECT_NEAR(value_of(terms, "end_angle_change_mrad", x),
              (less.end_angle - initial.end_angle) * 1e3, 1e-9);
  EXPECT_NEAR(value_of(terms, "shift_change_mm", x), (less.shift - initial.shift) * 1e3, 1e-6);
  EXPECT_NEAR(value_of(terms, "centre_station_change_mm", x),
              (less.centre_station - initial.centre_station) * 1e3, 1e-5);
  // Below the lower limit by (theta_0 - theta) - 0.1 mrad, in units of 1 mrad; inside the
  // upper one by as much plus twice the tolerance.
  const double short_by = initial.end_angle - less.end_angle;
  EXPECT_NEAR(constraint_of(terms, "end angle - initial's >= -0.1 mrad", x), short_by - 1e-4,
              1e-12);
  EXPECT_NEAR(constraint_of(terms, "end angle - initial's <= 0.1 mrad", x), -short_by - 1e-4,
              1e-12);
  OptimisationProblem p = t.problem({single_value_objective("QF7")});
  p.coefficient_constraints = terms.constraints;
  const double shift_off = std::abs(less.shift - initial.shift) - 0.01;
  const double largest = std::max(short_by - 1e-4, shift_off) / 1e-3;
  EXPECT_NEAR(measure_violation(p, x, Evaluation{}).largest, largest, 1e-6);
}

TEST(SameAlignment, AnOptimisationEndsWithinItsTolerance) {
  const track::RouteSpec route = cases::parse_case(route_case()).route;
  const OptimisedTransitions t(route, CoefficientSharing::kShared);
  OptimisationProblem p = t.problem({single_value_objective("QF7")});
  SameAlignmentTerms terms = same_alignment(t, route, {1e-4, 0.01, std::nullopt}, "same_alignment");
  p.coefficient_constraints.insert(p.coefficient_constraints.end(), terms.constraints.begin(),
                                   terms.constraints.end());
  p.coefficient_values = terms.values;
  // The analytic "QF": squared distance of A' to a curve turning 3.4 % less, off the alignment.
  const std::vector<double> target = t.full({-0.3, -2.0});
  AnalyticBatchEvaluator evaluator([&t, target](const std::vector<double>& x) {
    const std::vector<double> a = t.full(x);
    double d = 0.0;
    for (std::size_t j = 0; j < a.size(); ++j) d += std::pow(a[j] - target[j], 2);
    return std::map<std::string, double>{{"QF7", d}};
  });
  EvaluationLog log;
  OptimiserSettings s;
  s.max_evaluations = 400;  // the default method
  const OptimisationResult r = optimise(p, s, evaluator, log);
  ASSERT_TRUE(r.feasible) << r.message;
  const std::vector<double> best = t.full(r.best.coefficients);
  ASSERT_TRUE(untrimmed(best));
  const Reference initial = simpson(kEq11), found = simpson(best);
  const double slack = s.penalty.feasibility_tolerance * 1e-3;
  EXPECT_LE(std::abs(found.end_angle - initial.end_angle), 1e-4 + slack + 1e-12);
  EXPECT_LE(std::abs(found.shift - initial.shift), 0.01 + slack + 1e-9);
  // The recorded values are the optimum's changes, in mrad and mm.
  EXPECT_NEAR(r.best.values.at("end_angle_change_mrad"),
              (found.end_angle - initial.end_angle) * 1e3, 1e-9);
  EXPECT_NEAR(r.best.values.at("shift_change_mm"), (found.shift - initial.shift) * 1e3, 1e-6);
  // It moved towards the target, which lies off the alignment.
  EXPECT_GT(r.best.objectives[0], 0.0);
  EXPECT_LT(r.best.objectives[0], r.initial.objectives[0]);
  std::cout << "[measured] same alignment: QF " << r.initial.objectives[0] << " -> "
            << r.best.objectives[0] << ", end angle change "
            << r.best.values.at("end_angle_change_mrad") << " mrad, shift change "
            << r.best.values.at("shift_change_mm") << " mm in " << r.evaluations
            << " evaluations\n";
}

// A compound route ST-TC-CC-TC-ST with one shared curve: each transition is measured on its
// own, its entrance or exit circle, under its own prefix.
TEST(SameAlignment, EveryTransitionOfACompoundRouteIsHeldUnderItsPrefix) {
  nlohmann::json c = route_case();
  auto& sections = c["route"]["sections"];
  sections.push_back({{"transition", {{"length_m", 40.0}, {"shape", eq11_shape()}}}});
  sections.push_back({{"straight", {{"length_m", 20.0}}}});
  const track::RouteSpec route = cases::parse_case(c).route;
  const OptimisedTransitions t(route, CoefficientSharing::kShared);
  const SameAlignmentTerms terms = same_alignment(t, route, {1e-4, 0.01, 0.05}, "same_alignment");
  EXPECT_EQ(terms.constraints.size(), 12u);
  EXPECT_EQ(terms.constraints[0].name, "T1.end angle - initial's <= 0.1 mrad");
  EXPECT_EQ(terms.constraints[11].name, "T2.centre station - initial's >= -50 mm");
  ASSERT_EQ(terms.values.size(), 6u);
  EXPECT_EQ(terms.values[3].name, "T2.end_angle_change_mrad");
  const std::vector<double> x0 = t.problem({single_value_objective("QF7")}).initial;
  for (const auto& v : terms.values) EXPECT_NEAR(v.function(x0), 0.0, 1e-9) << v.name;
  // The shorter exit curve turns less, so the same change of curve moves its circle less.
  const std::vector<double> x = {-0.3, -2.0};
  const double entrance = value_of(terms, "T1.end_angle_change_mrad", x);
  const double exit = value_of(terms, "T2.end_angle_change_mrad", x);
  EXPECT_LT(entrance, 0.0);
  EXPECT_NEAR(exit / entrance, 40.0 / kL, 1e-12);
  const auto initial = initial_alignments(t, route);
  ASSERT_EQ(initial.size(), 2u);
  EXPECT_NEAR(initial[1].end_angle, 40.0 / (2 * kR), 1e-15);
}

OptimisationSpec section(const std::string& text) {
  const auto json = nlohmann::json::parse(text);
  JsonReader reader(json, "optimisation");
  return parse_optimisation_section(reader);
}

TEST(SameAlignment, ReadFromTheOptimisationSectionInItsUnits) {
  const OptimisationSpec spec =
      section(R"({"objective": "QF2", "same_alignment": {"end_angle_mrad": 0.1, "shift_mm": 10}})");
  ASSERT_TRUE(spec.same_alignment.has_value());
  EXPECT_DOUBLE_EQ(*spec.same_alignment->end_angle_rad, 1e-4);
  EXPECT_DOUBLE_EQ(*spec.same_alignment->shift_m, 0.01);
  EXPECT_FALSE(spec.same_alignment->centre_station_m.has_value());
  EXPECT_FALSE(section(R"({"objective": "QF2"})").same_alignment.has_value());
}

TEST(SameAlignment, BadSettingsAreRefusedNamingTheField) {
  const auto rejected = [](const std::string& setting) {
    return field_rejected(
        [&] { section(R"({"objective": "QF2", "same_alignment": )" + setting + "}"); });
  };
  EXPECT_EQ(rejected(R"({"end_angle_mrad": -0.1})"), "optimisation.same_alignment.end_angle_mrad");
  EXPECT_EQ(rejected(R"({"shift_mm": -1})"), "optimisation.same_alignment.shift_mm");
  EXPECT_EQ(rejected(R"({"centre_station_mm": -5})"),
            "optimisation.same_alignment.centre_station_mm");
  EXPECT_EQ(rejected(R"({"shift_mm": "10"})"), "optimisation.same_alignment.shift_mm");
  EXPECT_EQ(rejected(R"({"shift_m": 0.01})"), "optimisation.same_alignment.shift_m");
  EXPECT_EQ(rejected("{}"), "optimisation.same_alignment");
  EXPECT_EQ(rejected("10"), "optimisation.same_alignment");
  try {
    section(R"({"objective": "QF2", "same_alignment": {"shift_mm": -1}})");
    ADD_FAILURE() << "a negative tolerance was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(">= 0 (mm)"), std::string::npos) << e.what();
  }
  // Between two circles there is no straight to measure the shift from.
  nlohmann::json c = route_case();
  c["route"]["sections"][0] = {
      {"circle", {{"length_m", 20.0}, {"radius_m", 1200.0}, {"cant_m", 0.08}}}};
  c["optimisation"] = {{"objective", "QF7"}, {"same_alignment", {{"shift_mm", 10}}}};
  EXPECT_EQ(field_rejected([&] { prepare_optimisation(c, "between-circles"); }),
            "optimisation.same_alignment");
}

}  // namespace
}  // namespace tcopt::coordinator::test
