#pragma once

#include <array>

#include "common/vehicle/vehicle_track_model.h"

namespace tcopt::sim {

/// Number of quality functions of seed Sec. 3.3.
inline constexpr int kQualityFunctionCount = 9;

/// The nine integrands of seed Sec. 3.3 at one instant (before L_C⁻¹∫…dl):
/// Sums over the wheelsets run over every wheelset of the vehicle (the two-axle car: 1, 2).
///  QF1 |y₁| + |y₂|  (wheelset lateral displacements relative to their track frames, m)
///  QF2 Σ (ξx² + ξy²) over every loaded contact point (seed Eq. 12)
///  QF3 |ψ₁| + |ψ₂|  (wheelset yaw angles, rad)
///  QF4 Σ (|Fx·ξx| + |Fy·ξy|)  (tangential force times creepage, N)
///  QF5 Σ N·√(ξx² + ξy²)  (normal force times resultant creepage, N)
///  QF6 Σ N  (normal forces, N)
///  QF7 |ÿ₁| + |ÿ₂| + |ÿ_b|  (lateral accelerations relative to the track frames, seed Eq. 13;
///      b the car body)
///  QF8 |ÿ₁| + |ÿ₂|  (seed Eq. 14)
///  QF9 |ÿ_b|
/// `y` is the state and `ydot` its derivative at the same instant.
std::array<double, kQualityFunctionCount> quality_integrands(const vehicle::StateLayout& layout,
                                                             const double* y, const double* ydot,
                                                             const vehicle::ModelOutputs& outputs);

/// Trapezoidal accumulation of the integrands over the QF window in car-body arc length.
class QualityFunctionAccumulator {
 public:
  /// Window [begin_m, end_m], end_m > begin_m.
  QualityFunctionAccumulator(double begin_m, double end_m);
  /// Adds the sample at arc length `s_m`; samples must come in increasing s. The part of
  /// each interval inside the window is integrated, the integrand linear in between.
  void add(double s_m, const std::array<double, kQualityFunctionCount>& integrand);
  /// L_C⁻¹∫…dl for each QF, L_C = end − begin.
  std::array<double, kQualityFunctionCount> values() const;
  /// values()[q] of the samples so far: every integrand is non-negative, so it never
  /// decreases as samples are added and is a lower bound of the final value, bit for bit the
  /// same division as values().
  double lower_bound(int q) const;
  /// Length of the window covered by samples so far, m.
  double covered_m() const { return covered_m_; }

 private:
  double begin_m_, end_m_;
  bool has_last_ = false;
  double last_s_ = 0.0;
  std::array<double, kQualityFunctionCount> last_{};
  std::array<double, kQualityFunctionCount> sum_{};
  double covered_m_ = 0.0;
};

}  // namespace tcopt::sim
