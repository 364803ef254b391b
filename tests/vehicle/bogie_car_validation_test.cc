// The bogie passenger car in the nonlinear model against independent references
// (docs/model.md, "Bogie passenger car: validation table"): static wheel loads W/8, the car
// body's accelerometer in the seed circle against the linear reference's quasi-static lean,
// and the nonlinear critical speed beside the linear one.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "common/case/case.h"
#include "common/contact/rail_60e1_profile.h"
#include "common/contact/s1002_profile.h"
#include "common/sim/critical_speed.h"
#include "common/sim/simulation.h"
#include "common/vehicle/track_route_geometry.h"
#include "common/vehicle/vehicle_track_model.h"
#include "tests/support/run_command.h"
#include "tests/vehicle/linear_bogie_reference.h"
#include "tests/vehicle/model_fixture.h"

namespace tcopt::vehicle {
namespace {

const char* const kBogieCar = "cases/vehicles/bogie-passenger-car.json";

struct BogieFixture {
  VehicleTopology vehicle = load_vehicle(test_support::source_path(kBogieCar));
  TrackParameters track =
      load_track_parameters(test_support::source_path("cases/tracks/ballasted-track.json"));
  std::unique_ptr<contact::WheelRailGeometry> contact = sim::make_contact_geometry(vehicle, track);
};

ModelOutputs equilibrium_outputs(const BogieFixture& f, const RouteGeometry& route, double v) {
  ModelOptions options;
  options.speed_mps = v;
  const testing::AtEquilibrium e =
      testing::at_equilibrium(f.vehicle, f.track, *f.contact, route, options);
  EXPECT_TRUE(e.evaluated);
  return e.outputs;
}

TEST(BogieCar, StaticWheelLoadsAreAnEighthOfTheWeight) {
  const BogieFixture f;
  const track::Route route = testing::straight_route(100.0);
  const TrackRouteGeometry geometry(route);
  const ModelOutputs out = equilibrium_outputs(f, geometry, 1.0);
  const double weight = (32000.0 + 2 * 2615.0 + 4 * 1813.0) * track::kStandardGravity;
  ASSERT_EQ(out.wheels.size(), 4u);
  double worst = 0.0;
  for (const auto& wheelset : out.wheels) {
    for (const WheelOutput& w : wheelset) {
      EXPECT_NEAR(w.vertical_force_q_n, weight / 8, 1e-6 * weight / 8);
      worst = std::max(worst, std::abs(w.vertical_force_q_n / (weight / 8) - 1));
    }
  }
  std::printf("bogie car at rest: W/8 = %.3f N, largest relative deviation of a wheel load %.3g\n",
              weight / 8, worst);
}

TEST(BogieCar, BodyAccelerometerInTheSeedCircleMatchesTheLinearReference) {
  constexpr double kRadius = 600.0, kCant = 0.16, kBase = 1.5, v = 45.0;
  const BogieFixture f;
  const track::Route route = testing::circle_route(kRadius, kCant, 200.0);
  const TrackRouteGeometry geometry(route);
  const ModelOutputs out = equilibrium_outputs(f, geometry, v);
  const double sin_phi = kCant / kBase, cos_phi = std::sqrt(1 - sin_phi * sin_phi);
  const double a = v * v / kRadius * cos_phi - track::kStandardGravity * sin_phi;
  const double f_z = track::kStandardGravity * cos_phi + v * v / kRadius * sin_phi;
  const reference::LinearReference ref(
      reference::read_linear_vehicle(test_support::source_path(kBogieCar), track::kStandardGravity),
      reference::centred_contact(*f.contact, 3e-3, 2.1e11, 0.28));
  const double roll = ref.steady_curving(a)[ref.roll_dof(0)];
  const double expected = a * std::cos(roll) + f_z * std::sin(roll);
  std::printf("bogie car, seed circle at 45 m/s: reference %.4f, model %.4f m/s^2\n", expected,
              out.body_lateral_specific_force_mps2);
  // Measured: 2.8508 against 2.8543 m/s^2 (0.12 %; the two-axle car 0.14 %,
  // tests/vehicle/quasi_static_curving_test.cc). The reference leaves out the wheelsets' roll
  // and the contacts' load transfer: 1 %.
  EXPECT_NEAR(out.body_lateral_specific_force_mps2, expected, 0.01 * expected);
}

TEST(BogieCar, NonlinearCriticalSpeedLiesBelowTheLinearOne) {
  // The bisection below (20-100 m/s, 0.5 m/s): critical speed 42.66 m/s, bracket
  // [42.50, 42.81]; late amplitudes 0.0010 mm at 40 m/s (300 times below the 0.3 mm threshold)
  // and 0.97 mm at 45 m/s (a limit cycle, 3 times above). These two speeds are run here.
  const BogieFixture f;
  const cases::Case c = cases::load_case(test_support::source_path("cases/paper-route.json"));
  sim::CriticalSpeedOptions options;
  options.low_mps = 40.0;
  options.high_mps = 45.0;
  options.tolerance_mps = 6.0;
  const sim::CriticalSpeedResult r =
      sim::critical_speed(f.vehicle, f.track, *f.contact, c.simulation, options);
  ASSERT_EQ(r.runs.size(), 2u);
  EXPECT_TRUE(r.bracketed);
  for (const sim::StabilityRun& run : r.runs) {
    EXPECT_EQ(run.stable, run.speed_mps < 42.0)
        << run.speed_mps << " m/s, late " << run.late_amplitude_m << " m";
  }
  // The linear reference with the contact linearised at 0.5 mm (conicity 0.62): 46.8 m/s.
  // S1002/60E1's conicity rises further towards the centre, where the limit cycle lives, so
  // the nonlinear critical speed must lie below it; not far below: the two-axle car's is 0.88
  // of its own 0.5 mm value (63.5 against 71.8 m/s). Accepted: [0.8, 1.0] of the linear value.
  const reference::LinearReference ref(
      reference::read_linear_vehicle(test_support::source_path(kBogieCar), track::kStandardGravity),
      reference::centred_contact(*f.contact, 0.5e-3, 2.1e11, 0.28));
  const double linear = ref.critical_speed(1.0, 300.0, 1.0, 0.01);
  EXPECT_LE(r.lowest_unstable_mps, linear);
  EXPECT_GE(r.highest_stable_mps, 0.8 * linear);
}

// The full bisection (about ten runs of 150 m, labelled slow: tests/CMakeLists.txt) against
// the independent linear reference: the bracket must be found from the wide 20-100 m/s start,
// be no wider than the tolerance, and lie in [0.8, 1.0] of the linear critical speed with the
// contact linearised at 0.5 mm (46.8 m/s; the reasoning in the test above). The decisions must
// be monotone: every speed run below the bracket stable, every one above it unstable.
TEST(BogieCar, CriticalSpeedBisectionBracketsBelowTheLinearSpeed) {
  const BogieFixture f;
  const cases::Case c = cases::load_case(test_support::source_path("cases/paper-route.json"));
  sim::CriticalSpeedOptions options;
  options.low_mps = 20.0;
  options.high_mps = 100.0;
  options.tolerance_mps = 0.5;
  const sim::CriticalSpeedResult r =
      sim::critical_speed(f.vehicle, f.track, *f.contact, c.simulation, options);
  for (const sim::StabilityRun& run : r.runs)
    std::printf("v = %.2f m/s: %s, middle %.4f mm, late %.4f mm\n", run.speed_mps,
                run.stable ? "stable" : "unstable", run.middle_amplitude_m * 1e3,
                run.late_amplitude_m * 1e3);
  std::printf("critical speed %.2f m/s, bracket [%.2f, %.2f], bracketed %d\n", r.critical_speed_mps,
              r.highest_stable_mps, r.lowest_unstable_mps, r.bracketed ? 1 : 0);
  ASSERT_TRUE(r.bracketed);
  EXPECT_LE(r.lowest_unstable_mps - r.highest_stable_mps, options.tolerance_mps);
  EXPECT_GE(r.critical_speed_mps, r.highest_stable_mps);
  EXPECT_LE(r.critical_speed_mps, r.lowest_unstable_mps);
  for (const sim::StabilityRun& run : r.runs) {
    EXPECT_EQ(run.stable, run.speed_mps <= r.highest_stable_mps) << run.speed_mps << " m/s";
  }
  const reference::LinearReference ref(
      reference::read_linear_vehicle(test_support::source_path(kBogieCar), track::kStandardGravity),
      reference::centred_contact(*f.contact, 0.5e-3, 2.1e11, 0.28));
  const double linear = ref.critical_speed(1.0, 300.0, 1.0, 0.01);
  EXPECT_LE(r.lowest_unstable_mps, linear);
  EXPECT_GE(r.highest_stable_mps, 0.8 * linear);
}

}  // namespace
}  // namespace tcopt::vehicle
