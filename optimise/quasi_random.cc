#include "optimise/quasi_random.h"

#include <stdexcept>

namespace tcopt::coordinator {
namespace {

/// The first `count` primes, by trial division (count is the problem's dimension: small).
std::vector<unsigned> first_primes(std::size_t count) {
  std::vector<unsigned> primes;
  for (unsigned candidate = 2; primes.size() < count; ++candidate) {
    bool prime = true;
    for (unsigned p : primes) {
      if (p * p > candidate) break;
      if (candidate % p == 0) {
        prime = false;
        break;
      }
    }
    if (prime) primes.push_back(candidate);
  }
  return primes;
}

double radical_inverse(std::size_t index, unsigned base) {
  double value = 0.0;
  double digit_weight = 1.0 / base;
  while (index > 0) {
    value += static_cast<double>(index % base) * digit_weight;
    index /= base;
    digit_weight /= base;
  }
  return value;
}

}  // namespace

std::vector<double> halton_point(std::size_t index, std::size_t dimension) {
  if (index == 0) throw std::invalid_argument("halton_point: the index starts at 1");
  const std::vector<unsigned> primes = first_primes(dimension);
  std::vector<double> u(dimension);
  for (std::size_t i = 0; i < dimension; ++i) u[i] = radical_inverse(index, primes[i]);
  return u;
}

}  // namespace tcopt::coordinator
