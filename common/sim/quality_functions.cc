#include "common/sim/quality_functions.h"

#include <algorithm>
#include <cmath>

#include "common/vehicle/state_layout.h"

namespace tcopt::sim {

std::array<double, kQualityFunctionCount> quality_integrands(const vehicle::StateLayout& layout,
                                                             const double* y, const double* ydot,
                                                             const vehicle::ModelOutputs& outputs) {
  using vehicle::StateLayout;
  std::array<double, kQualityFunctionCount> f{};
  // Sums start from 0 and add in wheelset order: 0 + |y₁| + |y₂| is bit for bit the two-axle
  // car's |y₁| + |y₂|.
  double ws_acc = 0.0;
  for (std::size_t k = 0; k < layout.wheelset_count(); ++k) {
    const std::size_t w = layout.wheelset(k);
    f[0] += std::abs(y[w + StateLayout::kWsY]);
    f[2] += std::abs(y[w + StateLayout::kWsYaw]);
    ws_acc += std::abs(ydot[layout.velocity(w + StateLayout::kWsY)]);
  }
  for (const auto& wheelset : outputs.wheels) {
    for (const auto& wheel : wheelset) {
      for (const auto& p : wheel.points) {
        if (!p.active) continue;
        const double creep2 = p.creepage_x * p.creepage_x + p.creepage_y * p.creepage_y;
        f[1] += creep2;
        f[3] +=
            std::abs(p.creep_force_x_n * p.creepage_x) + std::abs(p.creep_force_y_n * p.creepage_y);
        f[4] += p.normal_force_n * std::sqrt(creep2);
        f[5] += p.normal_force_n;
      }
    }
  }
  const double body_acc = std::abs(ydot[layout.velocity(layout.car_body() + StateLayout::kY)]);
  f[6] = ws_acc + body_acc;
  f[7] = ws_acc;
  f[8] = body_acc;
  return f;
}

QualityFunctionAccumulator::QualityFunctionAccumulator(double begin_m, double end_m)
    : begin_m_(begin_m), end_m_(end_m) {}

void QualityFunctionAccumulator::add(double s_m,
                                     const std::array<double, kQualityFunctionCount>& f) {
  if (has_last_ && s_m > last_s_) {
    const double lo = std::max(last_s_, begin_m_), hi = std::min(s_m, end_m_);
    if (hi > lo) {
      const double span = s_m - last_s_;
      for (int q = 0; q < kQualityFunctionCount; ++q) {
        // Linear interpolation of the integrand at the clipped ends, then the trapezoid.
        const double f_lo = last_[q] + (f[q] - last_[q]) * (lo - last_s_) / span;
        const double f_hi = last_[q] + (f[q] - last_[q]) * (hi - last_s_) / span;
        sum_[q] += 0.5 * (f_lo + f_hi) * (hi - lo);
      }
      covered_m_ += hi - lo;
    }
  }
  has_last_ = true;
  last_s_ = s_m;
  last_ = f;
}

std::array<double, kQualityFunctionCount> QualityFunctionAccumulator::values() const {
  std::array<double, kQualityFunctionCount> v{};
  for (int q = 0; q < kQualityFunctionCount; ++q) v[q] = lower_bound(q);
  return v;
}

double QualityFunctionAccumulator::lower_bound(int q) const {
  return sum_[static_cast<std::size_t>(q)] / (end_m_ - begin_m_);
}

}  // namespace tcopt::sim
