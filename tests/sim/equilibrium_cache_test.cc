// Static equilibria shared across the jobs of a process: runs that start on the same track
// share one, the state and the whole run are bit for bit those of a fresh solution, anything
// the equilibrium depends on separates the keys, and memory stays bounded.
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "common/case/case.h"
#include "common/sim/contact_geometry_cache.h"
#include "common/sim/equilibrium_cache.h"
#include "common/sim/evaluate.h"
#include "common/track/route.h"
#include "common/vehicle/track_route_geometry.h"
#include "tests/support/run_command.h"

namespace tcopt::sim {
namespace {

cases::Case seed_route() {
  return cases::load_case(test_support::source_path("cases/paper-route.json"));
}

// The model of case `c` with the transition's coefficients `coefficients` (the case's when
// empty), with everything it refers to.
struct ModelOfCase {
  track::Route route;
  vehicle::TrackRouteGeometry geometry;
  std::shared_ptr<const contact::WheelRailGeometry> contact;
  vehicle::VehicleTrackModel model;
  ModelOfCase(const cases::Case& c, std::span<const double> coefficients)
      : route(route_with_coefficients(c, coefficients)),
        geometry(route),
        contact(shared_contact_geometry(c.vehicle, c.track)),
        model(c.vehicle, c.track, *contact, geometry, options(c)) {}
  static vehicle::ModelOptions options(const cases::Case& c) {
    vehicle::ModelOptions o;
    o.speed_mps = c.speed;
    o.start_arc_length_m = c.simulation.start_m;
    o.fastsim = c.simulation.fastsim;
    o.gravity_mps2 = c.gravity;
    return o;
  }
};

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

TEST(EquilibriumCache, RunsStartingOnTheSameStraightShareOneBitIdenticalState) {
  cases::Case c = seed_route();
  c.gravity = 9.81;  // a key no other test of this process has used
  const ModelOfCase seed(c, {});
  const std::vector<double> other_coefficients = {-0.2, 1.0, -1.8, 1.1};
  const ModelOfCase other(c, other_coefficients);
  // The route starts on 50 m of straight track: the transition's coefficients do not reach
  // the three frames at the start.
  EXPECT_EQ(seed.model.equilibrium_key(), other.model.equilibrium_key());
  const std::size_t hits = equilibrium_cache_hits();
  const std::vector<double> first = cached_equilibrium_state(seed.model);
  EXPECT_EQ(equilibrium_cache_hits(), hits);
  const std::vector<double> shared = cached_equilibrium_state(other.model);
  EXPECT_EQ(equilibrium_cache_hits(), hits + 1);
  EXPECT_TRUE(same_bits(first, seed.model.equilibrium_state()));
  EXPECT_TRUE(same_bits(shared, other.model.equilibrium_state()));
}

// In a curve the equilibrium comes from a dynamic relaxation and Newton's polish: still a
// function of the key alone, bit for bit, whatever the model computed before (its contact
// forces are remembered between evaluations) and whichever route object it reads.
TEST(EquilibriumCache, InTheTransitionTheStateIsAPureFunctionOfItsKey) {
  cases::Case c = seed_route();
  c.gravity = 9.8075;  // a key no other test of this process has used
  c.simulation.start_m = 100.0;
  c.simulation.end_m = 102.0;
  const ModelOfCase first(c, {});
  const ModelOfCase second(c, {});
  ASSERT_EQ(first.model.equilibrium_key(), second.model.equilibrium_key());
  // The second model has evaluated another state first.
  std::vector<double> elsewhere(second.model.size(), 0.0);
  std::vector<double> ydot(second.model.size());
  EXPECT_TRUE(second.model.evaluate(0.0, elsewhere.data(), ydot.data(), nullptr));
  const std::vector<double> fresh = first.model.equilibrium_state();
  EXPECT_TRUE(same_bits(fresh, second.model.equilibrium_state()));
  const std::size_t hits = equilibrium_cache_hits();
  EXPECT_TRUE(same_bits(fresh, cached_equilibrium_state(second.model)));
  EXPECT_TRUE(same_bits(fresh, cached_equilibrium_state(first.model)));
  EXPECT_EQ(equilibrium_cache_hits(), hits + 1);
  // A true rest point of the model there (the spin perturbations are no accelerations).
  ASSERT_TRUE(first.model.evaluate(0.0, fresh.data(), ydot.data(), nullptr));
  const vehicle::StateLayout& layout = first.model.layout();
  for (std::size_t i = layout.positions(); i < layout.size(); ++i) EXPECT_NEAR(ydot[i], 0.0, 1e-6);
}

TEST(EquilibriumCache, WhatTheEquilibriumDependsOnSeparatesTheKeys) {
  const cases::Case c = seed_route();
  const std::string key = ModelOfCase(c, {}).model.equilibrium_key();
  cases::Case heavier = c;
  heavier.vehicle.bodies[0].mass_kg += 1.0;
  cases::Case stiffer = c;
  stiffer.track.vertical.stiffness_npm *= 1.01;
  cases::Case faster = c;
  faster.speed += 0.5;
  cases::Case finer = c;
  finer.simulation.fastsim.strips += 1;
  cases::Case in_transition = c;  // starts where the coefficients shape the route
  in_transition.simulation.start_m = 100.0;
  for (const cases::Case* changed : {&heavier, &stiffer, &faster, &finer, &in_transition}) {
    EXPECT_NE(ModelOfCase(*changed, {}).model.equilibrium_key(), key);
  }
  const std::vector<double> other_coefficients = {-0.2, 1.0, -1.8, 1.1};
  EXPECT_NE(ModelOfCase(in_transition, {}).model.equilibrium_key(),
            ModelOfCase(in_transition, other_coefficients).model.equilibrium_key());
  // Another gravity gives another state, not only another key.
  cases::Case lighter = c;
  lighter.gravity = 9.0;
  EXPECT_FALSE(same_bits(cached_equilibrium_state(ModelOfCase(lighter, {}).model),
                         cached_equilibrium_state(ModelOfCase(c, {}).model)));
}

TEST(EquilibriumCache, AWholeRunIsBitForBitTheSameWithTheCachedState) {
  cases::Case c = seed_route();
  c.gravity = 9.79;  // unused by other tests: the first run solves the equilibrium afresh
  c.simulation.start_m = 40.0;
  c.simulation.end_m = 48.0;
  const std::size_t hits = equilibrium_cache_hits();
  const Evaluation fresh = evaluate(c, {});
  EXPECT_EQ(equilibrium_cache_hits(), hits);
  const Evaluation cached = evaluate(c, {});
  EXPECT_EQ(equilibrium_cache_hits(), hits + 1);
  ASSERT_EQ(fresh.run.status, RunStatus::kOk) << fresh.run.message;
  ASSERT_EQ(cached.run.status, RunStatus::kOk) << cached.run.message;
  EXPECT_EQ(
      std::memcmp(fresh.run.qf.data(), cached.run.qf.data(), sizeof(double) * fresh.run.qf.size()),
      0);
  EXPECT_EQ(fresh.run.statistics.steps, cached.run.statistics.steps);
  EXPECT_EQ(fresh.run.statistics.rhs_evaluations, cached.run.statistics.rhs_evaluations);
  EXPECT_EQ(fresh.run.max_y_over_q, cached.run.max_y_over_q);
}

TEST(EquilibriumCache, KeepsTheStatesUsedLastAndNoMore) {
  cases::Case c = seed_route();
  for (std::size_t i = 0; i < kEquilibriumCacheCapacity + 3; ++i) {
    c.speed = 30.0 + static_cast<double>(i);
    cached_equilibrium_state(ModelOfCase(c, {}).model);
    EXPECT_LE(equilibrium_cache_size(), kEquilibriumCacheCapacity);
  }
  EXPECT_EQ(equilibrium_cache_size(), kEquilibriumCacheCapacity);
  const std::size_t hits = equilibrium_cache_hits();
  c.speed = 30.0;  // the first one was evicted: solved again
  cached_equilibrium_state(ModelOfCase(c, {}).model);
  EXPECT_EQ(equilibrium_cache_hits(), hits);
  c.speed = 30.0 + static_cast<double>(kEquilibriumCacheCapacity + 2);  // the last is kept
  cached_equilibrium_state(ModelOfCase(c, {}).model);
  EXPECT_EQ(equilibrium_cache_hits(), hits + 1);
}

}  // namespace
}  // namespace tcopt::sim
