// The generator's arithmetic (common/util/deterministic_math.h) against independent
// references: the C library's sin and cos, a direct DFT, and SplitMix64's published output.
#include "common/util/deterministic_math.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

namespace tcopt {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(DeterministicMath, SinCosMatchTheLibraryToTwoUlp) {
  // Reference: the C library in extended precision (64-bit mantissa), so that its own
  // argument 2πt carries no double rounding.
  const long double pi = 3.141592653589793238462643383279502884L;
  double worst = 0.0;
  for (int i = -20000; i <= 20000; ++i) {
    const double turns = i / 7919.0;  // many quadrants and arguments, negative ones too
    const SinCos sc = sincos_turns(turns);
    const long double x = 2.0L * pi * (static_cast<long double>(turns) - std::floor(turns));
    worst = std::max({worst, static_cast<double>(std::fabs(sc.sin - std::sin(x))),
                      static_cast<double>(std::fabs(sc.cos - std::cos(x)))});
  }
  EXPECT_LT(worst, 4.5e-16);  // 2 ulp of values up to 1
  const SinCos quarter = sincos_turns(0.25);
  EXPECT_EQ(quarter.sin, 1.0);
  EXPECT_EQ(quarter.cos, 0.0);
}

TEST(DeterministicMath, FftIsTheDirectDft) {
  for (std::size_t n : {1u, 2u, 8u, 64u, 256u}) {
    std::vector<double> re(n), im(n);
    for (std::size_t j = 0; j < n; ++j) {
      re[j] = std::sin(0.37 * j + 0.1) + 0.5 * static_cast<double>(j % 3);
      im[j] = std::cos(1.3 * j) - 0.25;
    }
    for (int sign : {-1, 1}) {
      std::vector<double> fr = re, fi = im;
      fft_in_place(fr, fi, sign);
      for (std::size_t k = 0; k < n; ++k) {
        double dr = 0.0, di = 0.0;
        for (std::size_t j = 0; j < n; ++j) {
          const double a = sign * 2.0 * kPi * static_cast<double>(k * j) / static_cast<double>(n);
          dr += re[j] * std::cos(a) - im[j] * std::sin(a);
          di += re[j] * std::sin(a) + im[j] * std::cos(a);
        }
        EXPECT_NEAR(fr[k], dr, 1e-12 * static_cast<double>(n)) << "n " << n << " k " << k;
        EXPECT_NEAR(fi[k], di, 1e-12 * static_cast<double>(n)) << "n " << n << " k " << k;
      }
    }
  }
  std::vector<double> re(3), im(3);
  EXPECT_THROW(fft_in_place(re, im, 1), std::invalid_argument);
}

TEST(DeterministicMath, SplitMix64GivesTheReferenceSequence) {
  // The reference implementation's output for seed 1234567 (Vigna, splitmix64.c, as used to
  // seed xoshiro generators).
  SplitMix64 g(1234567);
  const std::uint64_t expected[] = {6457827717110365317ULL, 3203168211198807973ULL,
                                    9817491932198370423ULL, 4593380528125082431ULL,
                                    16408922859458223821ULL};
  for (std::uint64_t e : expected) EXPECT_EQ(g.next(), e);
  SplitMix64 u(42);
  for (int i = 0; i < 1000; ++i) {
    const double x = u.uniform();
    ASSERT_GE(x, 0.0);
    ASSERT_LT(x, 1.0);
  }
}

}  // namespace
}  // namespace tcopt
