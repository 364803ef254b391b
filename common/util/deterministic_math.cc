#include "common/util/deterministic_math.h"

#include <cmath>
#include <cstddef>
#include <stdexcept>

namespace tcopt {
namespace {

// 1/n! as the compiler rounds each quotient (a correctly rounded division, the same bits on
// every compiler that follows IEEE 754).
constexpr double kS3 = -1.0 / 6.0, kS5 = 1.0 / 120.0, kS7 = -1.0 / 5040.0, kS9 = 1.0 / 362880.0,
                 kS11 = -1.0 / 39916800.0, kS13 = 1.0 / 6227020800.0, kS15 = -1.0 / 1307674368000.0,
                 kS17 = 1.0 / 355687428096000.0;
constexpr double kC2 = -1.0 / 2.0, kC4 = 1.0 / 24.0, kC6 = -1.0 / 720.0, kC8 = 1.0 / 40320.0,
                 kC10 = -1.0 / 3628800.0, kC12 = 1.0 / 479001600.0, kC14 = -1.0 / 87178291200.0,
                 kC16 = 1.0 / 20922789888000.0;
constexpr double kTwoPi = 6.283185307179586;

}  // namespace

SinCos sincos_turns(double turns) {
  // The fraction of a turn: t − floor(t) is exact in binary floating point.
  const double t = turns - std::floor(turns);
  // The nearest quarter turn q/4; t − q/4 is exact (Sterbenz: both within a factor 2 when
  // q >= 1), within an eighth of a turn.
  const double q = std::floor(4.0 * t + 0.5);
  const double r = (t - 0.25 * q) * kTwoPi;  // |r| <= π/4
  const double z = r * r;
  const double s =
      r + r * z *
              (kS3 +
               z * (kS5 + z * (kS7 + z * (kS9 + z * (kS11 + z * (kS13 + z * (kS15 + z * kS17)))))));
  const double c =
      1.0 +
      z * (kC2 +
           z * (kC4 + z * (kC6 + z * (kC8 + z * (kC10 + z * (kC12 + z * (kC14 + z * kC16)))))));
  switch (static_cast<int>(q) & 3) {
    case 0:
      return {s, c};
    case 1:
      return {c, -s};
    case 2:
      return {-s, -c};
    default:
      return {-c, s};
  }
}

std::uint64_t SplitMix64::next() {
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double SplitMix64::uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

void fft_in_place(std::vector<double>& re, std::vector<double>& im, int sign) {
  const std::size_t n = re.size();
  if (im.size() != n || n == 0 || (n & (n - 1)) != 0) {
    throw std::invalid_argument("fft_in_place: equal lengths, a power of two, are needed");
  }
  if (sign != 1 && sign != -1) throw std::invalid_argument("fft_in_place: sign must be +-1");
  // Bit-reversal permutation.
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) {
      std::swap(re[i], re[j]);
      std::swap(im[i], im[j]);
    }
  }
  // Twiddles exp(sign·2πi·k/n) for k < n/2, each from its own exact fraction of a turn.
  std::vector<double> wr(n / 2), wi(n / 2);
  for (std::size_t k = 0; k < n / 2; ++k) {
    const SinCos w = sincos_turns(static_cast<double>(k) / static_cast<double>(n));
    wr[k] = w.cos;
    wi[k] = sign > 0 ? w.sin : -w.sin;
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const std::size_t half = len >> 1, stride = n / len;
    for (std::size_t start = 0; start < n; start += len) {
      for (std::size_t k = 0; k < half; ++k) {
        const double cr = wr[k * stride], ci = wi[k * stride];
        const std::size_t a = start + k, b = a + half;
        const double tr = re[b] * cr - im[b] * ci;
        const double ti = re[b] * ci + im[b] * cr;
        re[b] = re[a] - tr;
        im[b] = im[a] - ti;
        re[a] = re[a] + tr;
        im[a] = im[a] + ti;
      }
    }
  }
}

}  // namespace tcopt
