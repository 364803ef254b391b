#pragma once

#include <cstddef>
#include <vector>

namespace tcopt::coordinator {

/// Point `index` (>= 1) of the Halton sequence in [0, 1)^dimension: coordinate i is the
/// radical inverse of `index` in the i-th prime base (2, 3, 5, ...). Consecutive points fill
/// the unit cube evenly at every count (low discrepancy), unlike independent random draws,
/// and the sequence needs no seed: the same index gives the same point.
std::vector<double> halton_point(std::size_t index, std::size_t dimension);

}  // namespace tcopt::coordinator
