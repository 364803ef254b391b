// The circle a transition leads to: end angle, shift and centre station against the
// clothoid's series and against a plain Simpson integration of a polynomial's heading.
#include "common/track/circle_alignment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "tests/track/track_fixtures.h"

namespace tcopt::track {
namespace {

using namespace testing;

// Clothoid: theta(L) = L/(2R), p = L^2/(24R) - L^4/(2688R^3) + L^6/(506880R^5) - ...,
// x_c = L/2 - L^3/(240R^2) + L^5/(34560R^4) - ... (the Fresnel series of x(L), y(L) less
// R sin, R(1 - cos) of L/(2R)). The tolerances lie above the first term left out.
TEST(CircleAlignment, ClothoidMatchesItsSeries) {
  for (const auto& [L, R] : {std::pair{60.0, 600.0}, std::pair{102.5, 600.0}}) {
    const Route route(simple_route(family(ShapeFamily::kClothoid), 20, L, 30, R));
    const CircleAlignment a = circle_alignment(route, 1);
    EXPECT_DOUBLE_EQ(a.radius, R);
    EXPECT_NEAR(a.end_angle, L / (2 * R), 1e-15);
    const double left_out_p = std::pow(L, 6) / (506880 * std::pow(R, 5));
    EXPECT_NEAR(a.shift, L * L / (24 * R) - std::pow(L, 4) / (2688 * std::pow(R, 3)),
                2 * left_out_p)
        << L;
    const double left_out_x = std::pow(L, 5) / (34560 * std::pow(R, 4));
    EXPECT_NEAR(a.centre_station, L / 2 - std::pow(L, 3) / (240 * R * R), 2 * left_out_x) << L;
  }
}

// Seed Eq. 11 (A'_9..A'_6 = -5/18, 5/4, -2, 7/6): theta(l) = (L/R) G(l/L) with
// G(eta) = sum_i i A'_i eta^(i-1); x(L), y(L) by Simpson's rule on 20000 intervals.
TEST(CircleAlignment, PolynomialMatchesASimpsonIntegrationOfItsHeading) {
  const double L = 102.5, R = 600.0;
  const double a[4] = {-5.0 / 18.0, 1.25, -2.0, 7.0 / 6.0};
  const auto theta = [&](double l) {
    double G = 0.0;
    for (int j = 0; j < 4; ++j) G += (9 - j) * a[j] * std::pow(l / L, 8 - j);
    return L / R * G;
  };
  const int n = 20000;
  double x = 0.0, y = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    x += w * std::cos(theta(L * i / n));
    y += w * std::sin(theta(L * i / n));
  }
  x *= L / n / 3.0;
  y *= L / n / 3.0;
  const double end = theta(L);
  const Route route(
      simple_route(polynomial(9, {9, 8, 7, 6}, {a[0], a[1], a[2], a[3]}), 50, L, 100, R));
  const CircleAlignment c = circle_alignment(route, 1);
  EXPECT_NEAR(end, L / (2 * R), 1e-15);  // Eq. 11 turns as the clothoid does
  EXPECT_NEAR(c.end_angle, end, 1e-15);
  EXPECT_NEAR(c.shift, y - R * (1 - std::cos(end)), 1e-10);
  EXPECT_NEAR(c.centre_station, x - R * std::sin(end), 1e-9);
  // Not the clothoid's circle: the same end angle, another shift.
  EXPECT_GT(std::abs(c.shift - L * L / (24 * R)), 0.01);
}

// Magnitudes: a right-hand curve and the mirrored exit curve put the circle where the
// left-hand entrance curve does.
TEST(CircleAlignment, SameForRightHandAndExitCurves) {
  const double L = 60.0, R = 400.0;
  const CircleAlignment left =
      circle_alignment(Route(simple_route(family(ShapeFamily::kBloss), 20, L, 30, R)), 1);
  const Route right(
      simple_route(family(ShapeFamily::kBloss), 20, L, 30, R, 0.1, true, CurveDirection::kRight));
  for (int section : {1, 3}) {
    const CircleAlignment c = circle_alignment(right, section);
    EXPECT_NEAR(c.end_angle, left.end_angle, 1e-14) << section;
    EXPECT_NEAR(c.shift, left.shift, 1e-10) << section;
    EXPECT_NEAR(c.centre_station, left.centre_station, 1e-9) << section;
    EXPECT_GT(c.shift, 0.0);
  }
}

TEST(CircleAlignment, NeedsATransitionFromAStraightToACircle) {
  RouteSpec between_circles;
  between_circles.sections = {circle(20, 800, 0.1), transition(40, family(ShapeFamily::kClothoid)),
                              circle(20, 400, 0.16)};
  EXPECT_THROW(circle_alignment(Route(between_circles), 1), std::invalid_argument);
  EXPECT_THROW(circle_alignment(Route(paper_route()), 0), std::invalid_argument);
}

}  // namespace
}  // namespace tcopt::track
