// The seed study's cases (cases/seed/): they parse, and their polynomial is what the name
// and the seed figure say (order, terms, tangency, initial curve, objective, i_lim).
#include <gtest/gtest.h>

#include <cmath>

#include "common/case/case.h"
#include "common/track/polynomial_transition.h"
#include "common/util/json_reader.h"
#include "tests/support/run_command.h"

namespace tcopt {
namespace {

using test_support::source_path;

struct Expected {
  const char* file;
  int order;
  std::vector<int> terms;
  bool tangent_at_end;
  const char* objective;
};

const track::PolynomialSpec& transition(const cases::Case& c) {
  for (const auto& s : c.route.sections) {
    if (s.kind == track::SectionKind::kTransition) return s.shape.polynomial;
  }
  throw std::runtime_error("no transition");
}

class SeedCase : public ::testing::TestWithParam<Expected> {};

TEST_P(SeedCase, ParsesWithTheTermsAndTangencyItsNameSays) {
  const Expected& e = GetParam();
  const std::string path = source_path(std::string("cases/seed/") + e.file);
  const cases::Case c = cases::load_case(path);
  ASSERT_EQ(c.route.sections.size(), 3u);
  EXPECT_DOUBLE_EQ(c.speed, 45.0);
  EXPECT_DOUBLE_EQ(c.route.sections[1].length, 102.5);
  EXPECT_DOUBLE_EQ(c.route.sections[2].radius, 600.0);
  EXPECT_DOUBLE_EQ(c.route.sections[2].cant, 0.16);
  const track::PolynomialSpec& p = transition(c);
  EXPECT_EQ(p.order, e.order);
  EXPECT_EQ(p.terms, e.terms);
  EXPECT_EQ(p.tangent_at_end, e.tangent_at_end);

  // The initial curve is the seed's: Eq. 10 for the 7th order (A'4 = 0 when that term is
  // free), Eq. 11 for the 9th. Compare the normalised coefficients with the printed
  // fractions.
  const track::PolynomialTransition curve(p, "shape");
  const std::vector<double> eq10 = {1.0 / 7.0, -0.5, 0.5, 0.0};
  const std::vector<double> eq11 = {-5.0 / 18.0, 5.0 / 4.0, -2.0, 7.0 / 6.0};
  const std::vector<double>& expected = e.order == 7 ? eq10 : eq11;
  ASSERT_EQ(curve.normalised_coefficients().size(), e.terms.size());
  for (std::size_t i = 0; i < e.terms.size(); ++i) {
    EXPECT_NEAR(curve.normalised_coefficients()[i], expected[i], 1e-12) << "term " << e.terms[i];
  }
  EXPECT_TRUE(curve.within_bounds());
  // Tangency of k and h at l = 0 for every case (no l^3 term); at l = L the ramp slope
  // vanishes for these initial curves whether or not Eq. 8 is imposed.
  EXPECT_TRUE(curve.tangent_at_start());
  EXPECT_NEAR(curve.sample(0.0).curvature.d1, 0.0, 1e-12);
  EXPECT_NEAR(curve.sample(1.0).curvature.d1, 0.0, 1e-12);

  // The optimisation section: the seed's objective, tcopt's default method (no "algorithm")
  // with i_lim = 300, the budget issue 28 sets for the seed cases (the seed's Powell with
  // i_lim = 100 stops early in this model).
  const nlohmann::json root = read_json_file(path);
  EXPECT_EQ(root.at("optimisation").at("objective").get<std::string>(), e.objective);
  EXPECT_EQ(root.at("optimisation").at("optimiser").at("max_evaluations").get<int>(), 300);
  EXPECT_FALSE(root.at("optimisation").at("optimiser").contains("algorithm"));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, SeedCase,
    ::testing::Values(Expected{"fig3-order7-qf2-free-end.json", 7, {7, 6, 5}, false, "QF2"},
                      Expected{"fig4-order7-qf2-tangent.json", 7, {7, 6, 5, 4}, true, "QF2"},
                      Expected{"fig5-order9-qf2-tangent.json", 9, {9, 8, 7, 6}, true, "QF2"},
                      Expected{"fig6-order9-qf7-tangent.json", 9, {9, 8, 7, 6}, true, "QF7"}));

}  // namespace
}  // namespace tcopt
