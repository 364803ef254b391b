#pragma once
// Arithmetic whose bits are the same on every machine and with every C library: only +, −, ×,
// ÷ and √, which IEEE 754 rounds correctly, in a fixed order (the file is compiled without
// contraction into fused multiply-adds). The C library's sin and cos are not specified to the
// last bit and differ between versions, so a generator that must give the same realisation
// for a seed everywhere (track irregularities, common/track/irregularities.h) uses these.

#include <cstdint>
#include <vector>

namespace tcopt {

struct SinCos {
  double sin = 0.0;
  double cos = 1.0;
};

/// sin and cos of 2π·turns, for any finite `turns`: the integer part is dropped exactly, the
/// rest reduced to an eighth of a turn and evaluated by Taylor polynomials of degree 17/16
/// (truncation below 5e−17 there). Within 2 ulp of the true values.
SinCos sincos_turns(double turns);

/// SplitMix64 (Steele, Lea and Flood, "Fast splittable pseudorandom number generators",
/// OOPSLA 2014): a 64-bit state advanced by a fixed odd constant and mixed; its output for a
/// seed is fully specified by the algorithm, unlike std::uniform_real_distribution's.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next();
  /// Uniform on [0, 1): the top 53 bits of next() times 2^−53.
  double uniform();

 private:
  std::uint64_t state_;
};

/// In-place discrete Fourier transform of re + i·im (equal lengths, a power of two, >= 1):
/// X_k = Σ_n x_n·exp(sign·2πi·k·n/N), sign +1 or −1, unnormalised. Radix-2, decimation in
/// time, twiddles from sincos_turns().
void fft_in_place(std::vector<double>& re, std::vector<double>& im, int sign);

}  // namespace tcopt
