#pragma once
// Static equilibria computed once per process: a run starts from the model's static
// equilibrium (Newton's method; in a curve, or where Newton alone fails, after dynamic
// relaxation), which depends only on the vehicle, track, contact geometry, speed and the
// route's geometry at the start, not on the coefficients of a transition that begins later.
// An optimisation's jobs all start on the same straight track, so a worker solves it once.

#include <cstddef>
#include <vector>

#include "common/vehicle/vehicle_track_model.h"

namespace tcopt::sim {

/// model.equilibrium_state(), shared with every earlier call whose model had an equal
/// equilibrium_key() (compared byte for byte, so the state is bit for bit the one a fresh
/// solution gives). Keeps the kEquilibriumCacheCapacity states used last. Thread-safe.
/// Throws what equilibrium_state() throws (a failure is not cached).
std::vector<double> cached_equilibrium_state(const vehicle::VehicleTrackModel& model);

inline constexpr std::size_t kEquilibriumCacheCapacity = 16;

/// States held now (at most kEquilibriumCacheCapacity) and calls answered from the cache
/// since the process started.
std::size_t equilibrium_cache_size();
std::size_t equilibrium_cache_hits();

}  // namespace tcopt::sim
