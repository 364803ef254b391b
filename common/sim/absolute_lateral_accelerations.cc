#include "common/sim/absolute_lateral_accelerations.h"

#include <algorithm>
#include <limits>

#include "common/sim/quality_functions.h"

namespace tcopt::sim {

AbsoluteLateralAccelerations::AbsoluteLateralAccelerations(const vehicle::StateLayout& layout,
                                                           double begin_s, double end_s,
                                                           double per_second,
                                                           FrameAcceleration frame_acceleration)
    : layout_(layout),
      begin_s_(begin_s),
      end_s_(end_s),
      per_second_(per_second),
      frame_acceleration_(std::move(frame_acceleration)) {}

double AbsoluteLateralAccelerations::body_integral(const StepPolynomial& step, std::size_t body,
                                                   std::size_t velocity, double a, double b) {
  // ÿ's polynomial is the derivative of ẏ's (τ = t − t_end, as the integrator gives them).
  const std::span<const double> v = step.state(velocity, scratch_);
  // Degree at most 6, as integral_of_abs takes; at least 1 for a_F's slope.
  std::array<double, 7> p{};
  const std::size_t n = std::clamp<std::size_t>(v.size(), 2, p.size());
  for (std::size_t k = 1; k < v.size() && k <= p.size(); ++k)
    p[k - 1] = static_cast<double>(k) * v[k];
  // A step begins where the last one ended: its frame acceleration there is known already.
  if (last_.size() <= body) last_.resize(body + 1, {std::numeric_limits<double>::quiet_NaN(), 0.0});
  const double ta = step.t_end_s + a, tb = step.t_end_s + b;
  const double fa = last_[body].first == ta ? last_[body].second : frame_acceleration_(body, ta);
  const double fb = frame_acceleration_(body, tb);
  last_[body] = {tb, fb};
  const double slope = (fb - fa) / (b - a);
  p[0] += fa - slope * a;
  p[1] += slope;
  return integral_of_abs(std::span<const double>(p.data(), n), a, b);
}

void AbsoluteLateralAccelerations::add_step(const StepPolynomial& step) {
  using vehicle::StateLayout;
  const double lo = std::max(step.t_begin_s, begin_s_), hi = std::min(step.t_end_s, end_s_);
  if (!(hi > lo)) return;
  const double a = lo - step.t_end_s, b = hi - step.t_end_s;
  for (std::size_t k = 0; k < layout_.wheelset_count(); ++k) {
    wheelsets_ += body_integral(step, layout_.wheelset_body(k),
                                layout_.velocity(layout_.wheelset(k) + StateLayout::kWsY), a, b);
  }
  std::size_t car_body = 0;
  while (layout_.body(car_body) != layout_.car_body()) ++car_body;
  car_body_ +=
      body_integral(step, car_body, layout_.velocity(layout_.car_body() + StateLayout::kY), a, b);
}

std::array<double, 3> AbsoluteLateralAccelerations::values() const {
  return {(wheelsets_ + car_body_) * per_second_, wheelsets_ * per_second_,
          car_body_ * per_second_};
}

}  // namespace tcopt::sim
