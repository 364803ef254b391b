// The vehicle on irregular rails against independent references: a long lateral wave at low
// speed, which the wheelsets must follow (amplitude ratio → 1, phase → 0), and a vertical
// wave, whose wheel-load variation a closed-form linear mass-spring-damper chain of the same
// parameters predicts; and zero irregularities, which must change nothing.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <cstdio>

#include "common/case/case.h"
#include "common/contact/hertz.h"
#include "common/sim/contact_geometry_cache.h"
#include "common/sim/evaluate.h"
#include "common/vehicle/state_layout.h"
#include "tests/irregularity/irregularity_fixtures.h"

namespace tcopt::sim {
namespace {

using test_irregularity::measured;
using test_irregularity::straight_case;
using test_irregularity::track_with;
using vehicle::StateLayout;

constexpr double kPi = 3.14159265358979323846;

// Least-squares fit of c + a·sin(k·x) + b·cos(k·x): amplitude sqrt(a² + b²) and phase
// atan2(b, a) (a lead of the sine).
struct Harmonic {
  double amplitude = 0.0, phase_rad = 0.0, mean = 0.0;
};
Harmonic fit(const std::vector<double>& x, const std::vector<double>& y, double k) {
  Eigen::MatrixXd a(static_cast<Eigen::Index>(x.size()), 3);
  Eigen::VectorXd b(static_cast<Eigen::Index>(x.size()));
  for (std::size_t i = 0; i < x.size(); ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    a(r, 0) = 1.0;
    a(r, 1) = std::sin(k * x[i]);
    a(r, 2) = std::cos(k * x[i]);
    b(r) = y[i];
  }
  const Eigen::Vector3d c = a.colPivHouseholderQr().solve(b);
  return {std::hypot(c(1), c(2)), std::atan2(c(2), c(1)), c(0)};
}

TEST(IrregularTrack, ZeroIrregularitiesChangeNothingBitForBit) {
  // The irregular-rail path of the model (each wheel against its own rail, offsets added) with
  // every offset zero gives the design-rail run's every bit: the plumbing adds nothing.
  nlohmann::json smooth = read_json_file(test_support::source_path("cases/paper-route.json"));
  nlohmann::json irregular = smooth;
  irregular["track"] = track_with(measured(252.5, 0.5, 10.0, [](int, double) { return 0.0; }));
  const Evaluation a = evaluate(cases::parse_case(smooth), {});
  const Evaluation b = evaluate(cases::parse_case(irregular), {});
  ASSERT_EQ(a.run.status, RunStatus::kOk) << a.run.message;
  for (std::size_t q = 0; q < a.run.qf.size(); ++q) EXPECT_EQ(a.run.qf[q], b.run.qf[q]) << q;
  EXPECT_EQ(a.run.statistics.steps, b.run.statistics.steps);
  EXPECT_EQ(a.run.max_y_over_q, b.run.max_y_over_q);
  EXPECT_EQ(a.run.max_relative_lateral_m, b.run.max_relative_lateral_m);
}

// The leading wheelset's lateral displacement (in its track frame) on a straight route whose
// rails follow alignment = A sin(2π s/λ), fitted at the wavelength over the steady stretch.
Harmonic lateral_response(double wavelength_m, double speed_mps, double amplitude_mm) {
  constexpr double kLength_m = 700.0;
  const double k = 2.0 * kPi / wavelength_m;
  const nlohmann::json track = track_with(measured(kLength_m, 0.5, 40.0, [&](int q, double s) {
    return q == 0 ? amplitude_mm * std::sin(k * s) : 0.0;
  }));
  const cases::Case c = cases::parse_case(straight_case(kLength_m, speed_mps, track));
  const StateLayout layout(c.vehicle);
  const std::size_t ws = layout.wheelset_body(0);
  const double x_ws = c.vehicle.bodies[ws].x_m;
  std::vector<double> s, y;
  const Evaluation e = evaluate(c, {}, [&](const RunSample& sample) {
    const double s_ws = sample.s_m + x_ws;
    if (s_ws < 200.0 || s_ws > kLength_m - 60.0) return;
    s.push_back(s_ws);
    y.push_back(sample.state[layout.wheelset(0) + StateLayout::kWsY]);
  });
  EXPECT_EQ(e.run.status, RunStatus::kOk) << e.run.message;
  return fit(s, y, k);
}

TEST(IrregularTrack, WheelsetsFollowALongLateralWaveAtLowSpeed) {
  // At 10 m/s a 100 m wave is a 0.1 Hz steering input, far below every lateral mode: the
  // wheelsets roll along the rails (amplitude ratio 1, no phase), as a kinematic wheelset does
  // on a wave much longer than its own (6.3 m, docs/model.md Sec. 8). Shorter waves leave
  // them further behind; the limit is approached as the wave grows.
  const double amplitude_mm = 3.0;
  const Harmonic long_wave = lateral_response(100.0, 10.0, amplitude_mm);
  const Harmonic shorter = lateral_response(40.0, 10.0, amplitude_mm);
  const double ratio_long = long_wave.amplitude / (amplitude_mm * 1e-3);
  const double ratio_short = shorter.amplitude / (amplitude_mm * 1e-3);
  std::printf(
      "[measured] lateral wave 100 m at 10 m/s: amplitude ratio %.4f, phase %.3f deg; "
      "40 m: %.4f, %.3f deg\n",
      ratio_long, long_wave.phase_rad * 180.0 / kPi, ratio_short, shorter.phase_rad * 180.0 / kPi);
  EXPECT_NEAR(ratio_long, 1.0, 0.02);
  EXPECT_NEAR(long_wave.phase_rad * 180.0 / kPi, 0.0, 2.0);
  EXPECT_LE(std::abs(ratio_long - 1.0), std::abs(ratio_short - 1.0) + 1e-3);
  EXPECT_LE(std::abs(long_wave.phase_rad), std::abs(shorter.phase_rad) + 1e-4);
}

// Closed form: body share M on the wheelset's suspension (k_s, c_s), wheelset m_w on the
// contact spring k_c (both wheels, Hertz linearised at the static load) riding on the rails'
// level ζ, the rails on the track mass m_t on (k_t, c_t) to the ground. The dynamic load of
// both wheels is k_c (z_t + ζ − z_w); its amplitude per wheel for a unit ζ at ω.
double closed_form_load_per_wheel(const cases::Case& c, double omega, double level_m) {
  const StateLayout layout(c.vehicle);
  const std::size_t ws = layout.wheelset_body(0);
  double k_s = 0.0, c_s = 0.0;
  std::size_t car = 0, on_ws = 0, supports = 0;
  for (std::size_t b = 0; b < c.vehicle.bodies.size(); ++b) {
    if (c.vehicle.bodies[b].kind == vehicle::BodyKind::kCarBody) car = b;
  }
  for (const vehicle::Element& el : c.vehicle.elements) {
    if (el.upper == car && el.stiffness_npm[2] > 0.0) ++supports;
    if (el.lower == ws) {
      ++on_ws;
      k_s += el.stiffness_npm[2];
      c_s += el.damping_nspm[2];
    }
  }
  const double m_body =
      c.vehicle.bodies[car].mass_kg * static_cast<double>(on_ws) / static_cast<double>(supports);
  const double m_w = c.vehicle.bodies[ws].mass_kg;
  const double m_t = c.track.vertical.mass_kg, k_t = c.track.vertical.stiffness_npm,
               c_t = c.track.vertical.damping_nspm;
  // Hertz stiffness of one wheel at its static load, from the centred contact's curvatures.
  const auto geometry = shared_contact_geometry(c.vehicle, c.track);
  contact::WheelsetContacts wc;
  geometry->contacts(contact::WheelsetPose{}, &wc);
  const contact::ContactPoint& cp = wc.left.points[0];
  const double a = 0.5 * (cp.wheel_curvature_rolling_1pm + cp.rail_curvature_rolling_1pm);
  const double b = 0.5 * (cp.wheel_curvature_lateral_1pm + cp.rail_curvature_lateral_1pm);
  const double e = c.vehicle.wheel.young_modulus_pa, nu = c.vehicle.wheel.poisson_ratio;
  const double q0 = 0.5 * (m_body + m_w) * c.gravity;
  const double k_c =
      2.0 *
      contact::hertz_from_force(a, b, q0, contact::contact_modulus(e, nu, e, nu)).stiffness_Npm;
  using C = std::complex<double>;
  const C iw(0.0, omega);
  Eigen::Matrix3cd m;
  m << -omega * omega * m_body + iw * c_s + k_s, -iw * c_s - k_s, 0.0,     //
      -iw * c_s - k_s, -omega * omega * m_w + iw * c_s + k_s + k_c, -k_c,  //
      0.0, -k_c, -omega * omega * m_t + iw * c_t + k_t + k_c;
  const Eigen::Vector3cd f(0.0, k_c * level_m, -k_c * level_m);
  const Eigen::Vector3cd z = m.partialPivLu().solve(f);
  return std::abs(k_c * (z(2) + level_m - z(1))) / 2.0;
}

TEST(IrregularTrack, WheelLoadOnAVerticalWaveMatchesTheMassSpringDamperChain) {
  // λ = 8 m and 4 m: the wheelbase (8 m) is a whole number of waves, so both wheelsets are
  // excited in phase and the car body bounces without pitching: the chain per wheelset is the
  // exact linear model. At 45 m/s: 5.6 and 11.3 Hz, above the body's bounce (2.3 Hz) and far
  // below the wheelset on its track (about 40 Hz).
  constexpr double kLength_m = 200.0, kSpeed_mps = 45.0, kAmplitude_mm = 1.0;
  for (double wavelength_m : {8.0, 4.0}) {
    const double k = 2.0 * kPi / wavelength_m;
    const nlohmann::json track = track_with(measured(kLength_m, 0.25, 20.0, [&](int q, double s) {
      return q == 1 ? kAmplitude_mm * std::sin(k * s) : 0.0;
    }));
    const cases::Case c = cases::parse_case(straight_case(kLength_m, kSpeed_mps, track));
    const StateLayout layout(c.vehicle);
    const double x_ws = c.vehicle.bodies[layout.wheelset_body(0)].x_m;
    std::vector<double> s, q;
    const Evaluation e = evaluate(c, {}, [&](const RunSample& sample) {
      const double s_ws = sample.s_m + x_ws;
      if (s_ws < 90.0 || s_ws > kLength_m - 25.0) return;
      s.push_back(s_ws);
      q.push_back(sample.outputs->wheels[0][0].vertical_force_q_n);
    });
    ASSERT_EQ(e.run.status, RunStatus::kOk) << e.run.message;
    const Harmonic h = fit(s, q, k);
    const double reference = closed_form_load_per_wheel(c, k * kSpeed_mps, kAmplitude_mm * 1e-3);
    std::printf(
        "[measured] vertical wave %.0f m at 45 m/s: wheel-load amplitude %.1f N, closed "
        "form %.1f N (%+.2f %%), static %.0f N\n",
        wavelength_m, h.amplitude, reference, 100.0 * (h.amplitude / reference - 1.0), h.mean);
    EXPECT_NEAR(h.amplitude / reference, 1.0, 0.10) << wavelength_m << " m";
  }
}

}  // namespace
}  // namespace tcopt::sim
