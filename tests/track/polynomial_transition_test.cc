// Seed Eqs. (1)-(8): normalisation, tangency, trimming and the Sec. 5 coefficient sets.
#include "common/track/polynomial_transition.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/track/classic_shapes.h"
#include "common/util/input_error.h"

namespace tcopt::track {
namespace {

PolynomialSpec spec(int order, std::vector<int> terms, std::vector<double> a, bool tangent = false,
                    int selected = 0) {
  PolynomialSpec s;
  s.order = order;
  s.terms = std::move(terms);
  s.coefficients = std::move(a);
  s.tangent_at_end = tangent;
  s.selected_term = selected;
  return s;
}

PolynomialTransition make(const PolynomialSpec& s) { return PolynomialTransition(s, "shape"); }

// Seed Eqs. (9)-(11) written as the polynomial of Eq. (1): their WSR (Eq. 5) is exactly 1, and
// they equal the closed-form families.
TEST(PolynomialTransition, SeedEquations9To11HaveUnitWsrAndMatchTheirFamilies) {
  const auto eq9 = make(spec(5, {5, 4}, {-1.0 / 10, 1.0 / 4}));
  const auto eq10 = make(spec(7, {7, 6, 5}, {1.0 / 7, -1.0 / 2, 1.0 / 2}));
  const auto eq11 = make(spec(9, {9, 8, 7, 6}, {-5.0 / 18, 5.0 / 4, -2.0, 7.0 / 6}));
  EXPECT_NEAR(eq9.wsr(), 1.0, 1e-15);
  EXPECT_NEAR(eq10.wsr(), 1.0, 1e-15);
  EXPECT_NEAR(eq11.wsr(), 1.0, 1e-14);
  const auto bloss = make_bloss();
  const auto f10 = make_seed_eq10();
  const auto f11 = make_seed_eq11();
  for (double eta = 0.0; eta <= 1.0; eta += 0.05) {
    EXPECT_NEAR(eq9.sample(eta).curvature.value, bloss.sample(eta).curvature.value, 1e-14);
    EXPECT_NEAR(eq10.sample(eta).curvature.d1, f10.sample(eta).curvature.d1, 1e-13);
    EXPECT_NEAR(eq11.sample(eta).curvature.d2, f11.sample(eta).curvature.d2, 1e-11);
    EXPECT_NEAR(eq11.curvature_integral(eta), f11.curvature_integral(eta), 1e-14);
  }
  // Eq. (7)'s y at l = L in units of L^2/R is the sum of the A'_i.
  EXPECT_NEAR(eq11.lateral_polynomial(1.0), -5.0 / 18 + 5.0 / 4 - 2.0 + 7.0 / 6, 1e-15);
}

// Arbitrary coefficients, any order up to 16 and beyond: after Eqs. 5-6 the curve starts at 0
// and ends at 1 (k(L) = 1/R, h(L) = H), and Eq. (3)'s cant shape equals the curvature shape.
TEST(PolynomialTransition, NormalisationGivesEndValuesForArbitraryCoefficients) {
  const std::vector<PolynomialSpec> specs = {
      spec(4, {4, 3}, {2.5, -0.7}),
      spec(6, {6, 4, 3}, {-3.0, 11.0, 0.2}),
      spec(12, {12, 9, 5}, {0.3, -1.7, 40.0}),
      spec(16, {16, 15, 10, 4}, {1e-3, -2e-3, 0.5, 7.0}),
      spec(24, {24, 3}, {5.0, 1.0}),
  };
  for (const auto& s : specs) {
    PolynomialSpec keep = s;
    const auto p = make(keep);
    const ShapeSample start = p.sample(0.0), end = p.sample(1.0);
    EXPECT_EQ(start.curvature.value, 0.0) << "order " << s.order;
    EXPECT_NEAR(end.curvature.value, 1.0, 1e-13) << "order " << s.order;
    EXPECT_NEAR(end.cant.value, 1.0, 1e-13);
    double wsr = 0.0;
    for (std::size_t j = 0; j < s.terms.size(); ++j) {
      wsr += s.terms[j] * (s.terms[j] - 1.0) * p.normalised_coefficients()[j];
    }
    EXPECT_NEAR(wsr, 1.0, 1e-13);
  }
}

// Eq. (4) times L/H is g'(eta): i(0) = 0 exactly when the l^3 term is left out; Eq. (8) makes
// i(L) = 0 whichever coefficient is selected.
TEST(PolynomialTransition, TangencyAtBothEndsWithAnySelectedCoefficient) {
  const std::vector<int> terms = {9, 8, 7, 6, 5};
  for (int selected : terms) {
    const auto p = make(spec(9, terms, {0.1, -0.4, 0.9, 0.3, -0.2}, true, selected));
    EXPECT_EQ(p.selected_term(), selected);
    EXPECT_TRUE(p.tangent_at_start());
    EXPECT_EQ(p.sample(0.0).curvature.d1, 0.0);
    EXPECT_NEAR(p.sample(1.0).curvature.d1, 0.0, 1e-12) << "selected " << selected;
    EXPECT_NEAR(p.sample(1.0).curvature.value, 1.0, 1e-13);
  }
  // Without Eq. 8, i(L) != 0; with the l^3 term, i(0) != 0.
  const auto free_end = make(spec(7, {7, 6, 5}, {0.2, -0.5, 0.4}));
  EXPECT_GT(std::abs(free_end.sample(1.0).curvature.d1), 0.1);
  // A4 = -(60 * 0.1 + 6 * 1) / 24 = -0.5, WSR = 2: g = 1 - (1 - eta)^3, g'(0) = 3.
  const auto cubic = make(spec(5, {5, 4, 3}, {0.1, 0.2, 1.0}, true));
  EXPECT_NEAR(cubic.sample(0.3).curvature.value, 1 - 0.7 * 0.7 * 0.7, 1e-15);
  EXPECT_FALSE(cubic.tangent_at_start());
  EXPECT_NEAR(cubic.sample(0.0).curvature.d1, 3.0, 1e-14);
  EXPECT_NEAR(cubic.sample(1.0).curvature.d1, 0.0, 1e-13);
}

// Seed Eq. (8) in its own form, for the second coefficient: A''_(n-1) = -(sum of the other
// weighted coefficients) / ((n-1)(n-2)(n-3)).
TEST(PolynomialTransition, Equation8ForTheSecondCoefficient) {
  const std::vector<double> a = {-0.26498, 9.9, -2.736, 2.0801};
  const auto p = make(spec(9, {9, 8, 7, 6}, a, true));
  const double expected = -(9 * 8 * 7 * a[0] + 7 * 6 * 5 * a[2] + 6 * 5 * 4 * a[3]) / (8 * 7 * 6);
  EXPECT_NEAR(p.unnormalised_coefficients()[1], expected, 1e-13);
  EXPECT_NEAR(p.unnormalised_coefficients()[1], 1.3646, 2e-4);  // the seed's Fig. 5 value
}

// Seed Sec. 5 sets (highest order first). Interpretation (docs/track-geometry.md): Fig. 3 is
// 7th order, terms 7, 6, 5, no tangency; Fig. 4 is 7th order, terms 7..4 with a lost minus
// sign on A7, tangency at L; Figs.
// 5 and 6 are 9th order, terms 9..6, tangency at L (Fig. 6's caption says 7th order, but its
// set is a small change of Eq. 11 and satisfies Eq. 8 only as terms 9..6).
TEST(PolynomialTransition, SeedSection5SetsLoadAndNormalise) {
  struct Case {
    const char* figure;
    PolynomialSpec s;
  };
  const std::vector<Case> cases = {
      {"fig3", spec(7, {7, 6, 5}, {0.19999, -0.49975, 0.37363})},
      {"fig4", spec(7, {7, 6, 5, 4}, {-1.3015, 2.4063, -0.26081, 0.0081477}, true)},
      {"fig5", spec(9, {9, 8, 7, 6}, {-0.26498, 1.3646, -2.736, 2.0801}, true)},
      {"fig6", spec(9, {9, 8, 7, 6}, {-0.28031, 1.25, -1.9939, 1.1667}, true)},
  };
  for (const auto& c : cases) {
    const auto p = make(c.s);
    EXPECT_NEAR(p.sample(1.0).curvature.value, 1.0, 1e-12) << c.figure;
    EXPECT_EQ(p.sample(0.0).curvature.value, 0.0) << c.figure;
    if (c.s.tangent_at_end) {
      EXPECT_NEAR(p.sample(1.0).curvature.d1, 0.0, 1e-11) << c.figure;
    }
  }
  // Figs. 5 and 6 already satisfy Eq. (8) as printed (to their 5 digits), Fig. 4 once A7 is
  // negative, so the recomputed coefficient stays close to the printed one: evidence for the
  // readings.
  EXPECT_NEAR(make(cases[1].s).unnormalised_coefficients()[1], 2.4063, 2e-4);
  EXPECT_TRUE(make(cases[1].s).trimmed().empty());
  EXPECT_NEAR(make(cases[2].s).unnormalised_coefficients()[1], 1.3646, 1e-4);
  EXPECT_NEAR(make(cases[3].s).unnormalised_coefficients()[1], 1.25, 1e-4);
  // Fig. 3 without tangency keeps its slope at L.
  EXPECT_GT(make(cases[0].s).sample(1.0).curvature.d1, 1.0);
}

// A curve that dips below k = 0: trimmed to 0 there and reported (seed Sec. 4.1); the heading
// integral follows the trimmed curve.
TEST(PolynomialTransition, TrimsAndReportsOutOfRangeCurvature) {
  // g = (12 eta^2 - 3 eta) / 9 < 0 for eta < 1/4.
  const auto p = make(spec(4, {4, 3}, {1.0, -0.5}));
  ASSERT_EQ(p.trimmed().size(), 1u);
  EXPECT_NEAR(p.trimmed()[0].eta_begin, 0.0, 1e-15);
  EXPECT_NEAR(p.trimmed()[0].eta_end, 0.25, 1e-14);
  EXPECT_EQ(p.trimmed()[0].clamped_to, 0.0);
  EXPECT_EQ(p.sample(0.1).curvature.value, 0.0);
  EXPECT_EQ(p.sample(0.1).curvature.d1, 0.0);
  EXPECT_LT(p.raw_curvature(0.1).value, 0.0);
  EXPECT_EQ(p.curvature_integral(0.2), 0.0);
  // int_{1/4}^{1} (12 t^2 - 3 t) / 9 dt = 0.28125
  EXPECT_NEAR(p.curvature_integral(1.0), 0.28125, 1e-15);
  ASSERT_EQ(p.breakpoints().size(), 1u);
  EXPECT_NEAR(p.breakpoints()[0], 0.25, 1e-14);

  // Overshoot above 1 is trimmed to 1.
  const auto over = make(spec(6, {6, 5, 4}, {-2.0, 3.0, 0.5}));
  bool to_one = false;
  for (const auto& t : over.trimmed()) to_one |= t.clamped_to == 1.0;
  EXPECT_TRUE(to_one);
  for (double eta = 0.0; eta <= 1.0; eta += 0.01) {
    EXPECT_LE(over.sample(eta).curvature.value, 1.0);
    EXPECT_GE(over.sample(eta).curvature.value, 0.0);
  }

  PolynomialSpec reject = spec(4, {4, 3}, {1.0, -0.5});
  reject.out_of_range = OutOfRangePolicy::kReject;
  EXPECT_THROW(make(reject), InputError);
}

TEST(PolynomialTransition, BoundsAreReported) {
  PolynomialSpec s = spec(5, {5, 4}, {-0.1, 0.25});  // A' = (-0.1, 0.25)
  s.lower_bounds = {-1.0, 0.0};
  s.upper_bounds = {0.0, 1.0};
  EXPECT_TRUE(make(s).within_bounds());
  s.upper_bounds = {-0.2, 1.0};
  s.lower_bounds = {-1.0, 0.0};
  EXPECT_FALSE(make(s).within_bounds());
}

void expect_error(const PolynomialSpec& s, const std::string& field) {
  try {
    make(s);
    ADD_FAILURE() << "no error for " << field;
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
  }
}

TEST(PolynomialTransition, InvalidSpecsNameTheField) {
  expect_error(spec(3, {3}, {1.0}), "shape.order");
  expect_error(spec(25, {25, 3}, {1.0, 1.0}), "shape.order");
  expect_error(spec(7, {7}, {1.0}), "shape.terms");
  expect_error(spec(7, {6, 5}, {1.0, 1.0}), "shape.terms[0]");
  expect_error(spec(7, {7, 7}, {1.0, 1.0}), "shape.terms[1]");
  expect_error(spec(7, {7, 2}, {1.0, 1.0}), "shape.terms[1]");
  expect_error(spec(7, {7, 6}, {1.0}), "shape.coefficients");
  expect_error(spec(7, {7, 6}, {1.0, std::nan("")}), "shape.coefficients[1]");
  expect_error(spec(7, {7, 6, 5}, {1.0, 1.0, 1.0}, true, 4), "shape.selected_term");
  expect_error(spec(7, {7, 6, 5}, {1.0, 1.0, 1.0}, false, 6), "shape.selected_term");
  // WSR = 20 * 0.6 + 12 * (-1) = 0.
  expect_error(spec(5, {5, 4}, {0.6, -1.0}), "shape.coefficients");
  // Tangency leaves only a zero curve: A4 = -(60 * 0) / 24 = 0 with A5 = 0.
  expect_error(spec(5, {5, 4}, {0.0, 1.0}, true, 4), "shape.coefficients");
  PolynomialSpec b = spec(5, {5, 4}, {-0.1, 0.25});
  b.lower_bounds = {0.0, 0.0};
  b.upper_bounds = {0.0, 1.0};
  expect_error(b, "shape.lower_bounds[0]");
  b.upper_bounds = {1.0};
  expect_error(b, "shape.upper_bounds");
}

}  // namespace
}  // namespace tcopt::track
