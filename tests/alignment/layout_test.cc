// The layout the alignment writers read: its laws against the route they describe, the
// labels of each family, the fits and their stated errors.
#include "alignment/layout.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/util/input_error.h"
#include "tests/track/track_fixtures.h"

namespace tcopt::alignment {
namespace {

using namespace track::testing;
using track::CurveDirection;
using track::ShapeFamily;

/// Largest |law - route| of curvature and cant over every element, at 2000 points each.
void expect_laws_reproduce_route(const track::RouteSpec& spec, const Layout& layout,
                                 double k_tolerance, double h_tolerance) {
  const track::Route route(spec);
  for (const Element& e : layout.elements) {
    for (int q = 0; q <= 2000; ++q) {
      const double t = e.length * std::clamp(q / 2000.0, 1e-9, 1.0 - 1e-9);
      const track::TrackPoint p =
          route.at_in_section(e.section, e.s_begin + t, track::PositionMode::kSkip);
      const auto piece = [t](const std::vector<Law>& laws) {
        const Law* found = &laws.front();
        for (const Law& law : laws) {
          if (law.begin <= t) found = &law;
        }
        return found;
      };
      const Law* k = piece(e.curvature);
      const Law* h = piece(e.cant);
      ASSERT_NEAR(k->value(t - k->begin), p.k, k_tolerance) << e.family << " at t = " << t;
      ASSERT_NEAR(h->value(t - h->begin), p.h, h_tolerance) << e.family << " at t = " << t;
    }
  }
}

TEST(AlignmentLayout, EveryClassicFamilyIsItsOwnLawAndLabel) {
  // Each family as an entrance (left-hand) and an exit (right-hand) curve.
  const std::vector<std::pair<ShapeFamily, std::string>> families = {
      {ShapeFamily::kClothoid, "CLOTHOID"},
      {ShapeFamily::kBloss, "BLOSSCURVE"},
      {ShapeFamily::kCosine, "COSINECURVE"},
      {ShapeFamily::kSine, "SINECURVE"},
      {ShapeFamily::kHelmert, "HELMERTCURVE"}};
  for (const auto& [f, label] : families) {
    for (CurveDirection direction : {CurveDirection::kLeft, CurveDirection::kRight}) {
      const track::RouteSpec spec =
          simple_route(family(f), 30.0, 80.0, 50.0, 500.0, 0.12, true, direction);
      const Layout layout = make_layout(spec);
      ASSERT_EQ(layout.elements.size(), 5u);
      for (int i : {1, 3}) {
        const Element& e = layout.elements[i];
        EXPECT_EQ(e.label.horizontal, label);
        EXPECT_TRUE(e.label.exact);
        EXPECT_TRUE(e.curvature_exact && e.cant_exact) << e.family;
        // The label's base formula between the end values is the curve itself: rebuilt from
        // it, the curve is where the route is (the quadrature of the comparison, ~1e-9 m).
        EXPECT_LT(e.label.position_deviation_m, 1e-7) << e.family;
        EXPECT_LT(e.label.cant_deviation_m, 1e-12) << e.family;
      }
      // Helmert: two quadratic halves.
      if (f == ShapeFamily::kHelmert) EXPECT_EQ(layout.elements[1].curvature.size(), 2u);
      expect_laws_reproduce_route(spec, layout, 1e-14, 1e-12);
    }
  }
}

TEST(AlignmentLayout, PolynomialOfOrderNineIsOneSepticLawOrderTwelveIsFitted) {
  const track::RouteSpec eq11 =
      simple_route(polynomial(9, {9, 8, 7, 6}, {-5.0 / 18, 1.25, -2.0, 7.0 / 6}, true, 8));
  const Layout exact = make_layout(eq11);
  const Element& tc = exact.elements[1];
  ASSERT_EQ(tc.curvature.size(), 1u);
  EXPECT_TRUE(tc.curvature_exact);
  EXPECT_EQ(tc.curvature.front().degree(), 7);
  // Eq. 11's g has no eta^0..eta^3 terms: the fit's rounding noise there is dropped.
  for (int j = 0; j < 4; ++j) EXPECT_EQ(tc.curvature.front().c[j], 0.0) << j;
  EXPECT_EQ(tc.label.horizontal, "VIENNESEBEND");
  EXPECT_FALSE(tc.label.exact);
  // Eq. 11 is the Viennese base formula itself; only its cant, linear in height where IFC's
  // VIENNESEBEND blends the cant angle, differs: 2b [sin(dphi f) - f sin(dphi)] <= 0.12 mm.
  EXPECT_LT(tc.label.position_deviation_m, 1e-6);
  EXPECT_NEAR(tc.label.cant_deviation_m, 1.17e-4, 0.01e-4);
  expect_laws_reproduce_route(eq11, exact, 1e-14, 1e-12);

  const track::RouteSpec order12 = simple_route(polynomial(12, {12, 4}, {0.01, 1.0}));
  const Layout fitted = make_layout(order12);
  const Element& p12 = fitted.elements[1];
  EXPECT_FALSE(p12.curvature_exact);
  EXPECT_GT(p12.curvature.size(), 1u);
  EXPECT_LE(p12.position_error_m, LayoutTolerances{}.position_m);
  EXPECT_LE(p12.cant_error_m, LayoutTolerances{}.cant_m);
  EXPECT_LE(fitted.position_error_m, 1e-4);
  // The bound holds pointwise: the law's curvature error times L^2 / 2 per piece.
  expect_laws_reproduce_route(order12, fitted, 2.0 * 1e-4 / (102.5 * 102.5), 1e-5);
}

TEST(AlignmentLayout, TrimmedPolynomialHasConstantPiecesWhereItIsClamped) {
  // The seed's Fig. 4 set as printed with Eq. 8 recomputing A6 (the project's former reading,
  // docs/track-geometry.md): k = 0 for l/L < 0.0157.
  const track::RouteSpec spec =
      simple_route(polynomial(7, {7, 6, 5, 4}, {1.3015, 2.4063, -0.26081, 0.0081477}, true, 6));
  const Layout layout = make_layout(spec);
  const Element& tc = layout.elements[1];
  ASSERT_GE(tc.curvature.size(), 2u);
  EXPECT_EQ(tc.curvature.front().degree(), 0);
  EXPECT_EQ(tc.curvature.front().c[0], 0.0);
  EXPECT_NEAR(tc.curvature.front().length / 102.5, 0.0157, 0.0005);
  expect_laws_reproduce_route(spec, layout, 1e-14, 1e-12);
}

TEST(AlignmentLayout, WienerBogenCurvatureIsExactItsAngleFormCantIsFitted) {
  const track::RouteSpec spec = simple_route(family(ShapeFamily::kWienerBogen, 1.8));
  const Layout layout = make_layout(spec);
  const Element& tc = layout.elements[1];
  EXPECT_TRUE(tc.curvature_exact);
  EXPECT_FALSE(tc.cant_exact);  // h = 2b sin(phi_lo + dphi f): not a polynomial
  EXPECT_LE(tc.cant_error_m, 1e-5);
  EXPECT_EQ(tc.label.horizontal, "VIENNESEBEND");
  EXPECT_DOUBLE_EQ(tc.label.gravity_centre_line_height, 1.8);
  // IFC's cant factor takes cross slopes D/b where tcopt takes angles: with
  // dphi - sin(dphi) = 2.04e-4 rad here the curves part by about h_cg times that.
  EXPECT_GT(tc.label.position_deviation_m, 1e-4);
  EXPECT_LT(tc.label.position_deviation_m, 1e-3);
  EXPECT_LT(tc.label.cant_deviation_m, 1e-12);  // the angle form is IFC's own
  expect_laws_reproduce_route(spec, layout, 1e-14, 1e-5);
}

TEST(AlignmentLayout, ARouteBeyondTheTolerancesNamesItsSection) {
  const track::RouteSpec spec = simple_route(polynomial(12, {12, 4}, {0.01, 1.0}));
  // The order-12 curve needs two septic pieces for 0.1 mm; allowed one, it is refused.
  LayoutTolerances impossible;
  impossible.max_pieces = 1;
  try {
    make_layout(spec, impossible);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "route.sections[1].transition");
  }
}

}  // namespace
}  // namespace tcopt::alignment
