// The rails' forces on each wheelset: normal forces by Hertz theory, creep forces by FASTSIM
// (docs/model.md Sec. 5).
#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/Dense>

#include "common/contact/hertz.h"
#include "common/contact/kalker_coefficients.h"
#include "common/vehicle/contact_kinematics.h"
#include "common/vehicle/model_terms.h"

namespace tcopt::vehicle {
namespace {

using Vec3 = Eigen::Vector3d;

// Hertz theory needs both relative curvatures positive; a nearly conformal point (flange
// root against the rail's gauge corner) can give a tiny or negative lateral one. It is
// bounded so that the ellipse stays within Kalker's tabulated shapes (a/b within 1e±3).
constexpr double kMinCurvatureRatio = 1e-3;
constexpr double kMinCurvature_1pm = 1e-2;

// The wheelset's motion as each of its contact points needs it, in its frame F.
struct WheelsetAtContact {
  WheelsetOrientation orientation;
  Vec3 centre_m;      // wheelset centre from F's origin
  Vec3 centre_vel_F;  // absolute velocity of the centre
  Vec3 omega_F;       // absolute angular velocity, spin included
  // Each rail's displacement (left, right): its track mass's plus the irregularity's. The
  // rail's material velocity is the track mass's alone: a rail displaced by a geometric
  // irregularity does not move (docs/model.md "Track irregularities").
  std::array<Vec3, 2> rail_disp;
  Vec3 track_vel;
  double speed_for_creep_mps = 0.0;
};

// What a point's contact mechanics needs besides its geometry.
struct ContactMaterial {
  double contact_modulus_pa = 0.0;
  double shear_modulus_pa = 0.0;
  double friction_coefficient = 0.0;
  double poisson_ratio = 0.0;
  const contact::FastsimOptions* fastsim = nullptr;
};

struct PointForce {
  Vec3 force;   // on the wheel, in F
  Vec3 moment;  // about the wheelset centre
};

// Normal and creep forces of one loaded contact point; fills `po` when given.
PointForce point_force(const contact::ContactPoint& cp, int side, const WheelsetAtContact& ws,
                       const ContactMaterial& material, ContactPointOutput* po) {
  const double sigma = side == 0 ? 1.0 : -1.0;
  const double gamma = cp.contact_angle_rad;
  // The patch centre lies midway through the overlap of the undeformed surfaces: wheel and
  // rail are both steel, so each surface gives way by half the approach (Hertz), and the
  // wheel rolls on the radius r − δ/2 (docs/model.md Sec. 5).
  const Vec3 patch_F =
      Vec3(0.0, cp.track_y_m, cp.track_z_m + 0.5 * std::min(cp.gap_m, 0.0)) + ws.rail_disp[side];
  const ContactFrame frame = contact_frame(ws.orientation, patch_F - ws.centre_m, gamma, sigma);
  const Vec3& n = frame.normal;
  const Vec3& t_x = frame.tangent_x;
  const Vec3& t_y = frame.tangent_y;
  const Vec3& r = frame.lever_m;
  const Creepages cr =
      creepages(frame, ws.centre_vel_F, ws.omega_F, ws.track_vel, ws.speed_for_creep_mps);
  const double xi_x = cr.longitudinal;
  const double xi_y = cr.lateral;
  const double spin = cr.spin_1pm;
  double curv_a = 0.5 * (cp.wheel_curvature_rolling_1pm + cp.rail_curvature_rolling_1pm);
  double curv_b = 0.5 * (cp.wheel_curvature_lateral_1pm + cp.rail_curvature_lateral_1pm);
  curv_a = std::max({curv_a, kMinCurvature_1pm, kMinCurvatureRatio * curv_b});
  curv_b = std::max({curv_b, kMinCurvature_1pm, kMinCurvatureRatio * curv_a});
  const contact::HertzContact hz = contact::hertz_from_approach(
      curv_a, curv_b, cp.loaded_penetration_m, material.contact_modulus_pa);
  contact::FastsimInput fin;
  fin.a_m = hz.a_m;
  fin.b_m = hz.b_m;
  fin.creepage_x = xi_x;
  fin.creepage_y = xi_y;
  fin.spin_1pm = spin;
  fin.normal_force_N = hz.normal_force_N;
  fin.friction_coefficient = material.friction_coefficient;
  fin.shear_modulus_Pa = material.shear_modulus_pa;
  fin.kalker =
      contact::kalker_coefficients(std::clamp(hz.a_m / hz.b_m, 1e-4, 1e4), material.poisson_ratio);
  const contact::FastsimResult fr = contact::fastsim(fin, *material.fastsim);
  const Vec3 force = hz.normal_force_N * n + fr.force_x_N * t_x + fr.force_y_N * t_y;
  if (po) {
    po->active = true;
    po->normal_force_n = hz.normal_force_N;
    po->penetration_m = cp.loaded_penetration_m;
    po->contact_angle_rad = gamma;
    po->wheel_s_m = cp.wheel_s_m;
    po->rail_lateral_m = cp.rail_lateral_m;
    po->creepage_x = xi_x;
    po->creepage_y = xi_y;
    po->spin_1pm = spin;
    po->creep_force_x_n = fr.force_x_N;
    po->creep_force_y_n = fr.force_y_N;
    po->frictional_power_w = ws.speed_for_creep_mps * fr.frictional_power_per_speed_N;
    po->semi_axis_a_m = hz.a_m;
    po->semi_axis_b_m = hz.b_m;
    po->lead_m = frame.lead_m;
  }
  return {force, r.cross(force) + fr.spin_moment_Nm * n};
}

}  // namespace

bool VehicleTrackModel::wheelset_contact(std::size_t i, double t_s, const double* y,
                                         const BodyMotion& m, ContactLoads& c,
                                         ModelOutputs* out) const {
  const StateLayout& L = layout_;
  const auto q = [&](std::size_t j) { return y[j]; };
  const auto qd = [&](std::size_t j) { return y[L.velocity(j)]; };
  const std::size_t b = L.wheelset_body(i);
  const model::Kinematics& ws = m.kin[b];
  const std::size_t o = L.wheelset(i), t = L.track(i);
  const Vec3 track_disp(0.0, q(t), q(t + 1));
  const Vec3 track_vel(0.0, qd(t), qd(t + 1));
  contact::WheelsetPose pose;
  pose.lateral_m = q(o + StateLayout::kWsY) - q(t);
  pose.vertical_m = q(o + StateLayout::kWsZ) - q(t + 1);
  pose.roll_rad = q(o + StateLayout::kWsRoll);
  // On irregular track each wheel meets its own rail, displaced from its design position:
  // the geometry is asked for each wheel's pose relative to that rail (docs/model.md "Track
  // irregularities"). Without irregularities both are the wheelset's pose, as always.
  std::array<contact::WheelsetPose, 2> wheel_pose{pose, pose};
  std::array<Vec3, 2> rail_disp{track_disp, track_disp};
  const track::Irregularities* irregular = options_.irregularities;
  double relative_lateral_m = pose.lateral_m;
  if (irregular) {
    // The wheelset's frame's arc length, as body_motion() forms it.
    const double s_m =
        options_.start_arc_length_m + options_.speed_mps * t_s + vehicle_.bodies[b].x_m;
    const track::RailOffsets r = irregular->rail_offsets(s_m);
    wheel_pose[0].lateral_m -= r.left_lateral_m;
    wheel_pose[0].vertical_m -= r.left_vertical_m;
    wheel_pose[1].lateral_m -= r.right_lateral_m;
    wheel_pose[1].vertical_m -= r.right_vertical_m;
    rail_disp[0] += Vec3(0.0, r.left_lateral_m, r.left_vertical_m);
    rail_disp[1] += Vec3(0.0, r.right_lateral_m, r.right_vertical_m);
    relative_lateral_m = pose.lateral_m - 0.5 * (r.left_lateral_m + r.right_lateral_m);
  }
  for (const contact::WheelsetPose& p : wheel_pose) {
    if (std::abs(p.lateral_m) > kMaxRelativeLateral_m || std::abs(p.roll_rad) > 0.05 ||
        std::abs(p.vertical_m) > 0.05) {
      return false;
    }
  }
  if (out) out->relative_lateral_m[i] = relative_lateral_m;
  ContactLoads::OnWheelset& on_ws = c.on_wheelset[i];
  // A wheelset's contact forces depend only on time and its own and its track's coordinates:
  // the difference-quotient Jacobian moves one coordinate at a time, so most of its
  // evaluations find them unchanged (docs/model.md Sec. 9).
  const ContactKey key = {t_s,
                          q(o + StateLayout::kWsY),
                          q(o + StateLayout::kWsZ),
                          q(o + StateLayout::kWsRoll),
                          q(o + StateLayout::kWsYaw),
                          qd(o + StateLayout::kWsY),
                          qd(o + StateLayout::kWsZ),
                          qd(o + StateLayout::kWsRoll),
                          qd(o + StateLayout::kWsYaw),
                          y[L.spin(i)],
                          q(t),
                          q(t + 1),
                          qd(t),
                          qd(t + 1)};
  if (const ContactCacheEntry* hit = contact_cache_lookup(i, key)) {
    on_ws.force_F = Vec3(hit->wrench[0], hit->wrench[1], hit->wrench[2]);
    on_ws.moment_F = Vec3(hit->wrench[3], hit->wrench[4], hit->wrench[5]);
    c.track_force_F[i] = Vec3(hit->wrench[6], hit->wrench[7], hit->wrench[8]);
    if (out) out->wheels[i] = hit->wheels;
    return true;
  }
  contact::WheelsetContacts wc;
  if (irregular) {
    contact_.wheel_contacts(contact::Side::kLeft, wheel_pose[0], &wc.left, 0.0);
    contact_.wheel_contacts(contact::Side::kRight, wheel_pose[1], &wc.right, 0.0);
  } else {
    contact_.contacts(pose, &wc, 0.0);
  }
  const track::FrameMotion& f = m.frame[b];
  WheelsetAtContact at;
  at.orientation = wheelset_orientation(q(o + StateLayout::kWsYaw), q(o + StateLayout::kWsRoll));
  at.centre_m = ws.p;
  at.omega_F = f.angular_velocity + ws.omega_rel;
  at.centre_vel_F = f.velocity + f.angular_velocity.cross(ws.p) + ws.p_dot;
  at.rail_disp = rail_disp;
  at.track_vel = track_vel;
  at.speed_for_creep_mps = std::max(options_.speed_mps, model::kMinSpeed_mps);
  const ContactMaterial material{contact_modulus_pa_, shear_modulus_pa_,
                                 vehicle_.wheel.friction_coefficient, vehicle_.wheel.poisson_ratio,
                                 &options_.fastsim};
  Vec3 on_track = Vec3::Zero();
  std::array<WheelOutput, 2> wheels{};
  for (int side = 0; side < 2; ++side) {
    const double sigma = side == 0 ? 1.0 : -1.0;
    const contact::WheelContacts& wheel =
        wc.side(side == 0 ? contact::Side::kLeft : contact::Side::kRight);
    Vec3 wheel_force = Vec3::Zero();
    WheelOutput& wheel_out = wheels[side];
    for (int k = 0; k < wheel.count; ++k) {
      const contact::ContactPoint& cp = wheel.points[k];
      if (!(cp.loaded_penetration_m > 0.0)) continue;
      const PointForce p = point_force(cp, side, at, material, &wheel_out.points[k]);
      on_ws.force_F += p.force;
      on_ws.moment_F += p.moment;
      wheel_force += p.force;
    }
    on_track -= wheel_force;
    wheel_out.lateral_force_y_n = -sigma * wheel_force.y();
    wheel_out.vertical_force_q_n = wheel_force.z();
  }
  if (out) out->wheels[i] = wheels;
  c.track_force_F[i] = on_track;
  const Vec3& fc = on_ws.force_F;
  const Vec3& mc = on_ws.moment_F;
  contact_cache_store(
      i, key,
      {fc.x(), fc.y(), fc.z(), mc.x(), mc.y(), mc.z(), on_track.x(), on_track.y(), on_track.z()},
      wheels);
  return true;
}

}  // namespace tcopt::vehicle
