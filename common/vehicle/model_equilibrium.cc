// The model's static equilibrium (steady curving in a circle) and the key it is cached by.
#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

#include "common/contact/hertz.h"
#include "common/sim/integrator.h"
#include "common/util/key_bytes.h"
#include "common/vehicle/vehicle_track_model.h"

namespace tcopt::vehicle {
namespace {

// The model with its route frozen at t = 0: an autonomous system whose rest points are the
// steady states of the real one wherever the route is uniform (straight, circle).
class FrozenModel final : public sim::OdeSystem {
 public:
  explicit FrozenModel(const VehicleTrackModel& model) : model_(model) {}
  std::size_t size() const override { return model_.size(); }
  bool derivatives(double, const double* y, double* ydot) override {
    return model_.evaluate(0.0, y, ydot, nullptr);
  }

 private:
  const VehicleTrackModel& model_;
};

// Each struct the key depends on is written field by field through a structured binding:
// a struct that gains a field no longer compiles here, so the key cannot forget it.
void add(KeyBytes& key, const TrackDirection& d) {
  const auto& [mass, stiffness, damping] = d;
  key.add(mass).add(stiffness).add(damping);
}

void add(KeyBytes& key, const TrackParameters& t) {
  // The irregularities enter through the rails' offsets under the wheelsets at t = 0
  // (equilibrium_key()), all of them that the model at rest reads.
  const auto& [name, lateral, vertical, rail, irregularities] = t;
  (void)irregularities;
  key.add(name);
  add(key, lateral);
  add(key, vertical);
  const auto& [profile, inclination, gauge] = rail;
  key.add(profile).add(inclination).add(gauge);
}

void add(KeyBytes& key, const contact::ContactSetup& s) {
  const auto& [inclination_n, gauge, gauge_depth, flange_back, taping_line, radius, gap_tolerance,
               scan_step] = s;
  key.add(inclination_n).add(gauge).add(gauge_depth).add(flange_back).add(taping_line);
  key.add(radius).add(gap_tolerance).add(scan_step);
}

void add(KeyBytes& key, const contact::Profile& p) {
  key.add(std::span<const double>(p.lateral_points_m()));
  key.add(std::span<const double>(p.depth_points_m()));
}

void add(KeyBytes& key, const track::FrameGeometry& g) {
  const auto& [x, y, z, heading, k, k_rate, cant, cant_rate, cant_accel, slope, height_curv] = g;
  key.add(x).add(y).add(z).add(heading).add(k).add(k_rate).add(cant).add(cant_rate);
  key.add(cant_accel).add(slope).add(height_curv);
}

}  // namespace

std::string VehicleTrackModel::equilibrium_key() const {
  KeyBytes key;
  key.add(serialise(vehicle_));
  add(key, track_);
  // The profiles and set-up the geometry was built from (the model reads the geometry, which
  // need not be the one the vehicle's and track's profile names would give).
  add(key, contact_.wheel());
  add(key, contact_.rail());
  add(key, contact_.setup());
  // The options, except the start's arc length (it enters through the frames below).
  const auto& [speed, start, fastsim, gravity, irregularities] = options_;
  (void)start;
  const auto& [strips, elements_per_strip] = fastsim;
  key.add(speed).add(gravity).add(strips).add(elements_per_strip);
  for (const Body& b : vehicle_.bodies) add(key, route_.at(options_.start_arc_length_m + b.x_m));
  if (irregularities) {
    key.add("irregular rails");
    for (std::size_t i = 0; i < layout_.wheelset_count(); ++i) {
      const Body& b = vehicle_.bodies[layout_.wheelset_body(i)];
      const track::RailOffsets r =
          irregularities->rail_offsets(options_.start_arc_length_m + b.x_m);
      key.add(r.left_lateral_m)
          .add(r.left_vertical_m)
          .add(r.right_lateral_m)
          .add(r.right_vertical_m);
    }
  }
  return key.str();
}

std::vector<double> VehicleTrackModel::equilibrium_state() const {
  const StateLayout& L = layout_;
  std::vector<double> y(L.size(), 0.0);
  // Initial guess from the static loads: each track deflected by its wheelset's axle load,
  // the wheels pressed in by the Hertz approach of their share, every rigid body as high as
  // the mean of what it rests on (the preload holds the elements at zero deflection).
  contact::WheelsetContacts wc;
  contact_.contacts(contact::WheelsetPose{}, &wc);
  std::vector<double> body_z(vehicle_.bodies.size(), 0.0);
  for (std::size_t i = 0; i < L.wheelset_count(); ++i) {
    const std::size_t b = L.wheelset_body(i);
    const double weight_per_ws =
        (loads_.carried_mass_kg[b] + vehicle_.bodies[b].mass_kg) * options_.gravity_mps2;
    const double z_track = -weight_per_ws / track_.vertical.stiffness_npm;
    double approach = 1e-4;
    if (wc.left.count > 0) {
      const contact::ContactPoint& cp = wc.left.points[0];
      const double A = 0.5 * (cp.wheel_curvature_rolling_1pm + cp.rail_curvature_rolling_1pm);
      const double B = 0.5 * (cp.wheel_curvature_lateral_1pm + cp.rail_curvature_lateral_1pm);
      if (A > 0.0 && B > 0.0) {
        approach =
            contact::hertz_from_force(A, B, 0.5 * weight_per_ws, contact_modulus_pa_).approach_m;
      }
    }
    y[L.track(i) + 1] = z_track;
    y[L.wheelset(i) + StateLayout::kWsZ] = z_track - approach;
    body_z[b] = z_track - approach;
  }
  // On irregular rails each wheelset starts where its rails are: shifted by their mean
  // displacement and rolled by their height difference, the bodies above by the mean of what
  // they rest on (Newton's method then starts as close as on design rails).
  std::vector<double> body_y(vehicle_.bodies.size(), 0.0);
  if (options_.irregularities) {
    const double rail_distance_m = 2.0 * contact_.rail_centre_offset_m();
    for (std::size_t i = 0; i < L.wheelset_count(); ++i) {
      const std::size_t b = L.wheelset_body(i);
      const track::RailOffsets r = options_.irregularities->rail_offsets(
          options_.start_arc_length_m + vehicle_.bodies[b].x_m);
      body_y[b] = 0.5 * (r.left_lateral_m + r.right_lateral_m);
      body_z[b] += 0.5 * (r.left_vertical_m + r.right_vertical_m);
      y[L.wheelset(i) + StateLayout::kWsY] = body_y[b];
      y[L.wheelset(i) + StateLayout::kWsZ] = body_z[b];
      y[L.wheelset(i) + StateLayout::kWsRoll] =
          (r.left_vertical_m - r.right_vertical_m) / rail_distance_m;
    }
  }
  const std::vector<std::size_t> order = top_down_order(vehicle_);
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    if (!vehicle_.bodies[*it].rigid()) continue;
    double sum = 0.0, count = 0.0;
    double lowest = std::numeric_limits<double>::infinity(), highest = -lowest;
    for (const Element& el : vehicle_.elements) {
      if (el.upper != *it) continue;
      sum += body_z[el.lower];
      count += 1.0;
      lowest = std::min(lowest, body_z[el.lower]);
      highest = std::max(highest, body_z[el.lower]);
    }
    // The mean, or exactly the common value when all are equal (the two-axle car's guess).
    body_z[*it] = lowest == highest ? lowest : sum / count;
    y[L.body(*it) + StateLayout::kZ] = body_z[*it];
    if (options_.irregularities) {
      double lateral_sum = 0.0;
      for (const Element& el : vehicle_.elements) {
        if (el.upper == *it) lateral_sum += body_y[el.lower];
      }
      body_y[*it] = lateral_sum / count;
      y[L.body(*it) + StateLayout::kY] = body_y[*it];
    }
  }

  // The guess is made for level straight track; there Newton's method from it converges in
  // a few iterations. In a curve or cant it does not (the cant deficiency moves the wheelsets
  // across contact-point jumps, where the residual is not smooth): a damped Newton run from
  // it spent 40 iterations and failed, so it is not tried there.
  bool level_straight = true;
  for (const Body& b : vehicle_.bodies) {
    const track::FrameGeometry g = route_.at(options_.start_arc_length_m + b.x_m);
    level_straight = level_straight && g.curvature_1pm == 0.0 && g.curvature_rate_1pm2 == 0.0 &&
                     g.cant_angle_rad == 0.0 && g.cant_angle_rate_1pm == 0.0 &&
                     g.cant_angle_accel_1pm2 == 0.0;
  }
  if (level_straight) {
    std::vector<double> polished = y;
    if (newton_equilibrium(polished)) return polished;
  }
  // Otherwise relax the model dynamically first, with the route frozen at t = 0 so that the
  // steady state is a rest point of the damped system, and polish by Newton after each chunk.
  // The relaxation's path needs no accuracy (Newton's polish sets the result), so its
  // tolerances are loose; the chunks start short and double (up to 0.25 s), since the
  // wheelsets settle into Newton's reach within a few hundredths of a second in the seed
  // route's curve (docs/model.md Sec. 9).
  FrozenModel frozen(*this);
  sim::IntegratorOptions relax;
  relax.relative_tolerance = 1e-3;
  relax.absolute_tolerance = 1e-6;
  relax.wall_clock_limit_s = 60.0;
  sim::Integrator integrator(frozen, y, 0.0, relax);
  constexpr double kFirstChunk_s = 0.02, kLongestChunk_s = 0.25, kLongestRelaxation_s = 10.0;
  double t_s = 0.0;
  for (double chunk_s = kFirstChunk_s; t_s < kLongestRelaxation_s;
       chunk_s = std::min(2.0 * chunk_s, kLongestChunk_s)) {
    t_s += chunk_s;
    const sim::AdvanceResult step = integrator.advance_to(t_s);
    if (step.status != sim::RunStatus::kOk) break;
    std::vector<double> trial(integrator.state().begin(), integrator.state().end());
    for (std::size_t i = L.positions(); i < 2 * L.positions(); ++i) trial[i] = 0.0;
    if (newton_equilibrium(trial)) return trial;
    // Where a second contact point sits right at zero penetration the residual is not smooth
    // and Newton may stall; a state relaxed for 2 s and at rest to within 1e-4 m/s² is then
    // accepted.
    std::vector<double> ydot(L.size());
    if (t_s >= 2.0 && evaluate(0.0, integrator.state().data(), ydot.data(), nullptr)) {
      double worst = 0.0;
      for (std::size_t i = L.positions(); i < L.size(); ++i)
        worst = std::max(worst, std::abs(ydot[i]));
      for (std::size_t i = 0; i < L.positions(); ++i)
        worst = std::max(worst, std::abs(ydot[i]) * 1e3);
      if (worst < 1e-4)
        return std::vector<double>(integrator.state().begin(), integrator.state().end());
    }
  }
  throw std::runtime_error(
      "equilibrium: no static equilibrium found by Newton's method after dynamic relaxation");
}

bool VehicleTrackModel::newton_equilibrium(std::vector<double>& y) const {
  // Unknowns: the positions and the spin perturbations; residuals: their accelerations.
  const StateLayout& L = layout_;
  const std::size_t positions = L.positions();
  const std::size_t unknowns = positions + L.wheelset_count();
  const auto unknown_index = [&](std::size_t j) {
    return j < positions ? j : L.spin(j - positions);
  };
  std::vector<double> ydot(L.size(), 0.0);
  const auto residual = [&](const std::vector<double>& state_vec, Eigen::VectorXd& r) {
    if (!evaluate(0.0, state_vec.data(), ydot.data(), nullptr)) return false;
    for (std::size_t j = 0; j < unknowns; ++j) {
      const std::size_t idx = j < positions ? L.velocity(j) : L.spin(j - positions);
      r(static_cast<Eigen::Index>(j)) = ydot[idx];
    }
    return true;
  };
  const auto n = static_cast<Eigen::Index>(unknowns);
  Eigen::VectorXd r(n), r_trial(n), r_step(n);
  Eigen::MatrixXd jac(n, n);
  if (!residual(y, r)) return false;
  for (int iter = 0; iter < 40; ++iter) {
    if (r.lpNorm<Eigen::Infinity>() < 1e-9) return true;
    for (std::size_t j = 0; j < unknowns; ++j) {
      const std::size_t idx = unknown_index(j);
      const double h = idx < positions ? 1e-8 : 1e-6;
      std::vector<double> yp = y;
      yp[idx] += h;
      if (!residual(yp, r_step)) return false;
      jac.col(static_cast<Eigen::Index>(j)) = (r_step - r) / h;
    }
    const Eigen::VectorXd dx = jac.partialPivLu().solve(-r);
    // Damped step: halve until the residual falls (the Hertz law is stiff near contact).
    double lambda = 1.0;
    bool improved = false;
    for (int ls = 0; ls < 30; ++ls) {
      std::vector<double> trial = y;
      for (std::size_t j = 0; j < unknowns; ++j) {
        trial[unknown_index(j)] += lambda * dx(static_cast<Eigen::Index>(j));
      }
      if (residual(trial, r_trial) && r_trial.norm() < r.norm()) {
        y = std::move(trial);
        r = r_trial;
        improved = true;
        break;
      }
      lambda *= 0.5;
    }
    if (!improved) break;
  }
  return r.lpNorm<Eigen::Infinity>() < 1e-6;
}

}  // namespace tcopt::vehicle
