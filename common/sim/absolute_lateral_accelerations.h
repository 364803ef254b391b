#pragma once
// QF7-QF9 with absolute instead of relative lateral accelerations, reported beside the QFs
// (summary.json "qf_absolute", docs/model.md "QF7-QF9: relative or absolute accelerations").
// The QFs take ÿ, the acceleration relative to each body's track-following frame F, as the
// seed's Eq. 13 does (its model is written in those moving frames). A body's acceleration in the
// inertial frame, along F's lateral axis, adds the frame's own: v² k cos Φ (the centripetal
// acceleration of the frame's origin, projected into the canted plane). Terms proportional to
// the body's offset y (y Ψ̇², y Φ̇², ...) and the projection of the centre line's vertical
// acceleration are left out: below 1e-3 m/s² on the seed's routes.

#include <array>
#include <functional>
#include <utility>
#include <vector>

#include "common/sim/integrator.h"
#include "common/vehicle/state_layout.h"

namespace tcopt::sim {

class AbsoluteLateralAccelerations {
 public:
  /// v² k cos Φ of body b's frame at time t, m/s².
  using FrameAcceleration = std::function<double(std::size_t body, double t_s)>;

  /// The same window and normalisation as QualityFunctionIntegrals: [begin_s, end_s] in time,
  /// `per_second` = v / L_C.
  AbsoluteLateralAccelerations(const vehicle::StateLayout& layout, double begin_s, double end_s,
                               double per_second, FrameAcceleration frame_acceleration);
  /// Adds the part of the step inside the window: ∫|ÿ + a_F| dt per body, with a_F linear over
  /// the step between its values at the step's ends (exact for the polynomial ÿ).
  void add_step(const StepPolynomial& step);
  /// QF7, QF8, QF9 with absolute accelerations (L_C⁻¹∫…dl, m/s²).
  std::array<double, 3> values() const;

 private:
  double body_integral(const StepPolynomial& step, std::size_t body, std::size_t velocity, double a,
                       double b);
  const vehicle::StateLayout& layout_;
  double begin_s_, end_s_, per_second_;
  FrameAcceleration frame_acceleration_;
  double wheelsets_ = 0.0, car_body_ = 0.0;
  std::vector<double> scratch_;
  std::vector<std::pair<double, double>> last_;  ///< per body: the last time asked, its value
};

}  // namespace tcopt::sim
