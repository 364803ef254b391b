// The model reuses a wheelset's contact forces when their inputs repeat bit for bit, and each
// body's track-frame motion when its arc length does: the derivatives must be exactly those of
// a model that computes everything afresh.
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "common/case/case.h"
#include "common/sim/evaluate.h"
#include "common/track/route.h"
#include "common/vehicle/vehicle_track_model.h"
#include "tests/support/two_axle_layout.h"
#include "tests/vehicle/model_fixture.h"

namespace tcopt::vehicle {
namespace {

const StateLayout& st = test_support::two_axle_layout();

TEST(ContactReuse, DerivativesAreBitForBitThoseOfAFreshModel) {
  const testing::ModelFixture f;
  const track::Route route = testing::circle_route(600.0, 0.16, 200.0);
  const TrackRouteGeometry geometry(route);
  ModelOptions options;
  options.speed_mps = 45.0;
  VehicleTrackModel reused(f.vehicle, f.track, *f.contact, geometry, options);
  const std::vector<double> rest = reused.equilibrium_state();
  // A difference-quotient Jacobian's pattern: the base state, then one coordinate moved at
  // a time and put back, at two times; every evaluation is compared with a fresh model's.
  std::vector<double> a(st.size()), b(st.size());
  int compared = 0;
  for (const double t : {0.0, 0.01}) {
    for (int round = 0; round < 2; ++round) {
      for (std::size_t j = 0; j < st.size(); ++j) {
        std::vector<double> y = rest;
        y[st.velocity(st.wheelset(0))] = 0.01 * round;  // a moving state
        y[j] += 1e-7 * (1.0 + static_cast<double>(j));
        VehicleTrackModel fresh(f.vehicle, f.track, *f.contact, geometry, options);
        ASSERT_TRUE(reused.derivatives(t, rest.data(), a.data()));
        ASSERT_TRUE(fresh.derivatives(t, rest.data(), b.data()));
        EXPECT_EQ(std::memcmp(a.data(), b.data(), sizeof(double) * a.size()), 0);
        ASSERT_TRUE(reused.derivatives(t, y.data(), a.data()));
        ASSERT_TRUE(fresh.derivatives(t, y.data(), b.data()));
        EXPECT_EQ(std::memcmp(a.data(), b.data(), sizeof(double) * a.size()), 0)
            << "t = " << t << ", coordinate " << j;
        ++compared;
      }
    }
  }
  EXPECT_EQ(compared, 4 * static_cast<int>(st.size()));
}

// In the transition every body's frame (position, heading, curvature, cant and their rates)
// changes with the arc length; times repeat, alternate and return, as the Newton iterations,
// the Jacobian and the output samples of a run call the model.
TEST(ContactReuse, TrackFramesRememberedPerBodyGiveAFreshModelsDerivatives) {
  const testing::ModelFixture f;
  const cases::Case c = cases::load_case(test_support::source_path("cases/paper-route.json"));
  const track::Route route(sim::route_with_coefficients(c, {}));
  const TrackRouteGeometry geometry(route);
  ModelOptions options;
  options.speed_mps = 45.0;
  options.start_arc_length_m = 100.0;  // car body in the transition (50-152.5 m)
  VehicleTrackModel reused(f.vehicle, f.track, *f.contact, geometry, options);
  std::vector<double> y(st.size(), 0.0);
  y[st.wheelset(0) + StateLayout::kWsZ] = -1e-4;  // in contact
  y[st.wheelset(1) + StateLayout::kWsZ] = -1e-4;
  std::vector<double> a(st.size()), b(st.size());
  ModelOutputs out_a, out_b;
  int compared = 0;
  for (const double t : {0.0, 0.0, 0.013, 0.013, 0.0, 0.5, 0.013, 1.0 / 3.0, 1.0 / 3.0}) {
    VehicleTrackModel fresh(f.vehicle, f.track, *f.contact, geometry, options);
    ASSERT_TRUE(reused.derivatives(t, y.data(), a.data()));
    ASSERT_TRUE(fresh.derivatives(t, y.data(), b.data()));
    EXPECT_EQ(std::memcmp(a.data(), b.data(), sizeof(double) * a.size()), 0) << "t = " << t;
    VehicleTrackModel fresh_outputs(f.vehicle, f.track, *f.contact, geometry, options);
    ASSERT_TRUE(reused.evaluate(t, y.data(), a.data(), &out_a));
    ASSERT_TRUE(fresh_outputs.evaluate(t, y.data(), b.data(), &out_b));
    EXPECT_EQ(std::memcmp(a.data(), b.data(), sizeof(double) * a.size()), 0) << "t = " << t;
    EXPECT_EQ(out_a.body_lateral_specific_force_mps2, out_b.body_lateral_specific_force_mps2);
    y[st.velocity(st.body(0) + StateLayout::kY)] += 1e-3;  // and the state moves
    ++compared;
  }
  EXPECT_EQ(compared, 9);
  // The frames did change along the transition: derivatives at two times differ.
  VehicleTrackModel fresh(f.vehicle, f.track, *f.contact, geometry, options);
  ASSERT_TRUE(fresh.derivatives(0.0, y.data(), a.data()));
  ASSERT_TRUE(fresh.derivatives(0.5, y.data(), b.data()));
  EXPECT_NE(std::memcmp(a.data(), b.data(), sizeof(double) * a.size()), 0);
}

}  // namespace
}  // namespace tcopt::vehicle
