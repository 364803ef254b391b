// The Halton sequence of the global phase against its definition: coordinate i of point k is
// the radical inverse of k in the i-th prime base (digits of k mirrored about the point).
#include <gtest/gtest.h>

#include <stdexcept>

#include "optimise/quasi_random.h"

namespace tcopt::coordinator {
namespace {

TEST(Halton, GivesTheRadicalInversesInThePrimeBases) {
  // k = 1..4 in base 2: 0.1, 0.01, 0.11, 0.001 (binary); in base 3: 1/3, 2/3, 1/9, 4/9;
  // k = 6 in base 5 is 11 (two digits): 1/5 + 1/25.
  const std::vector<double> p1 = halton_point(1, 3);
  EXPECT_DOUBLE_EQ(p1[0], 0.5);
  EXPECT_DOUBLE_EQ(p1[1], 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(p1[2], 0.2);
  EXPECT_DOUBLE_EQ(halton_point(2, 2)[0], 0.25);
  EXPECT_DOUBLE_EQ(halton_point(2, 2)[1], 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(halton_point(3, 2)[0], 0.75);
  EXPECT_DOUBLE_EQ(halton_point(3, 2)[1], 1.0 / 9.0);
  EXPECT_DOUBLE_EQ(halton_point(4, 2)[1], 4.0 / 9.0);
  EXPECT_DOUBLE_EQ(halton_point(6, 3)[2], 1.0 / 5.0 + 1.0 / 25.0);
  // The fourth and fifth bases are 7 and 11.
  EXPECT_DOUBLE_EQ(halton_point(1, 5)[3], 1.0 / 7.0);
  EXPECT_DOUBLE_EQ(halton_point(1, 5)[4], 1.0 / 11.0);
  EXPECT_THROW(halton_point(0, 2), std::invalid_argument);
}

TEST(Halton, FillsTheSquareEvenly) {
  // The first 144 points put 15 to 17 into each of the 3 x 3 cells of the unit square
  // (16 expected); independent uniform draws would scatter by about +-4 (one standard
  // deviation of a binomial(144, 1/9)) and often by twice that.
  int cells[3][3] = {};
  for (std::size_t k = 1; k <= 144; ++k) {
    const std::vector<double> u = halton_point(k, 2);
    ASSERT_GE(u[0], 0.0);
    ASSERT_LT(u[0], 1.0);
    ++cells[static_cast<int>(u[0] * 3)][static_cast<int>(u[1] * 3)];
  }
  for (const auto& row : cells)
    for (int count : row) EXPECT_NEAR(count, 16, 1);
}

}  // namespace
}  // namespace tcopt::coordinator
