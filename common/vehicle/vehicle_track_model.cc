#include "common/vehicle/vehicle_track_model.h"

#include <cmath>
#include <cstring>
#include <exception>
#include <string>

#include "common/contact/hertz.h"
#include "common/util/input_error.h"
#include "common/vehicle/model_terms.h"

namespace tcopt::vehicle {
namespace {

using Vec3 = Eigen::Vector3d;

}  // namespace

VehicleTrackModel::VehicleTrackModel(const VehicleTopology& vehicle, const TrackParameters& track,
                                     const contact::WheelRailGeometry& contact,
                                     const RouteGeometry& route, const ModelOptions& options)
    : vehicle_(vehicle),
      layout_((vehicle.validate(), vehicle)),
      track_(track),
      contact_(contact),
      route_(route),
      options_(options) {
  track_.validate();
  options_.fastsim.validate();
  if (!(options_.speed_mps >= model::kMinSpeed_mps) || !std::isfinite(options_.speed_mps)) {
    throw InputError("case.speed_mps",
                     "must be a finite speed >= " + std::to_string(model::kMinSpeed_mps) +
                         " m/s, got " + std::to_string(options_.speed_mps));
  }
  require_finite("case.start_arc_length_m", options_.start_arc_length_m);
  if (!(options_.gravity_mps2 > 0.0) || !std::isfinite(options_.gravity_mps2)) {
    throw InputError("case.gravity_mps2", "must be a finite acceleration > 0 m/s^2, got " +
                                              std::to_string(options_.gravity_mps2));
  }
  rest_height_m_ = contact_.rest_height_m();
  const contact::RigidContact centred = contact_.rigid_contact(0.0);
  rest_radius_m_ = centred.contacts.left.points[0].rolling_radius_m;
  if (!(rest_radius_m_ > 0.0)) rest_radius_m_ = vehicle_.wheel.nominal_radius_m;
  const double e = vehicle_.wheel.young_modulus_pa, nu = vehicle_.wheel.poisson_ratio;
  contact_modulus_pa_ = contact::contact_modulus(e, nu, e, nu);
  shear_modulus_pa_ = e / (2.0 * (1.0 + nu));

  loads_ = static_loads(vehicle_, options_.gravity_mps2);
  // Each end's attachment relative to its body's reference point: the centre of gravity of a
  // rigid body, the axle centre at rest height of a wheelset (docs/model.md Sec. 4).
  const auto reference = [&](const Body& b) {
    return Vec3(b.x_m, 0.0, b.rigid() ? b.cg_height_m : rest_height_m_);
  };
  for (std::size_t i = 0; i < vehicle_.elements.size(); ++i) {
    const Element& el = vehicle_.elements[i];
    const Vec3 point(el.point_m[0], el.point_m[1], el.point_m[2]);
    ElementTerms t;
    t.arm_upper = point - reference(vehicle_.bodies[el.upper]);
    t.arm_lower = point - reference(vehicle_.bodies[el.lower]);
    t.stiffness = Vec3(el.stiffness_npm[0], el.stiffness_npm[1], el.stiffness_npm[2]);
    t.damping = Vec3(el.damping_nspm[0], el.damping_nspm[1], el.damping_nspm[2]);
    t.rotational_stiffness =
        Vec3(el.rotational_stiffness_nmprad[0], el.rotational_stiffness_nmprad[1],
             el.rotational_stiffness_nmprad[2]);
    t.rotational_damping = Vec3(el.rotational_damping_nmsprad[0], el.rotational_damping_nmsprad[1],
                                el.rotational_damping_nmsprad[2]);
    t.rotational = el.has_rotational();
    t.preload_n = loads_.element_preload_n[i];
    elements_.push_back(t);
  }
  contact_cache_.resize(layout_.wheelset_count());
  frame_cache_.resize(vehicle_.bodies.size());
  wheelset_of_body_.assign(vehicle_.bodies.size(), 0);
  for (std::size_t k = 0; k < layout_.wheelset_count(); ++k)
    wheelset_of_body_[layout_.wheelset_body(k)] = k;
}

const VehicleTrackModel::ContactCacheEntry* VehicleTrackModel::contact_cache_lookup(
    std::size_t wheelset, const ContactKey& key) const {
  auto& slots = contact_cache_[wheelset];
  const auto same = [&](const ContactCacheEntry& e) {
    return e.valid && std::memcmp(e.key.data(), key.data(), sizeof(double) * key.size()) == 0;
  };
  if (same(slots[0])) return &slots[0];
  if (same(slots[1])) {
    // Found again: the state the Jacobian is formed about. It moves to the slot that later
    // misses do not overwrite.
    std::swap(slots[0], slots[1]);
    return &slots[0];
  }
  return nullptr;
}

void VehicleTrackModel::contact_cache_store(std::size_t wheelset, const ContactKey& key,
                                            const std::array<double, 9>& wrench,
                                            const std::array<WheelOutput, 2>& wheels) const {
  ContactCacheEntry& e = contact_cache_[wheelset][1];
  e.key = key;
  e.wrench = wrench;
  e.wheels = wheels;
  e.valid = true;
}

const track::FrameMotion& VehicleTrackModel::frame_at(std::size_t body, double s_m) const {
  FrameCacheEntry& e = frame_cache_[body];
  if (!e.valid || std::memcmp(&e.s_m, &s_m, sizeof s_m) != 0) {
    e.motion = track::frame_motion(route_.at(s_m), options_.speed_mps, options_.gravity_mps2);
    e.s_m = s_m;
    e.valid = true;
  }
  return e.motion;
}

bool VehicleTrackModel::derivatives(double t_s, const double* y, double* ydot) {
  return evaluate(t_s, y, ydot, nullptr);
}

bool VehicleTrackModel::evaluate(double t_s, const double* y, double* ydot,
                                 ModelOutputs* out) const {
  try {
    const StateLayout& L = layout_;
    for (std::size_t i = 0; i < L.size(); ++i) {
      if (!std::isfinite(y[i])) return false;
    }
    // Frames: every body in its own track frame at s + x (car body at s, the two-axle car's
    // wheelsets at s ± a).
    const double s_body = options_.start_arc_length_m + options_.speed_mps * t_s;
    BodyMotion motion;
    body_motion(s_body, y, motion);
    BodyWrenches wrenches;
    suspension_wrenches(motion, wrenches);
    // Wheel/rail contact (docs/model.md Sec. 5), in each wheelset's frame.
    ContactLoads contact;
    if (out) {
      out->wheels.resize(L.wheelset_count());
      out->relative_lateral_m.resize(L.wheelset_count());
    }
    for (std::size_t i = 0; i < L.wheelset_count(); ++i) {
      if (!wheelset_contact(i, t_s, y, motion, contact, out)) return false;
    }
    rigid_body_equations(s_body, motion, wrenches, ydot, out);
    wheelset_equations(motion, wrenches, contact, ydot);
    track_equations(y, contact, ydot);
    // Kinematic rows: d(position)/dt = velocity.
    for (std::size_t i = 0; i < L.positions(); ++i) ydot[i] = y[L.velocity(i)];
    return true;
  } catch (const std::exception&) {
    // A library call refused its input (e.g. a contact outside Hertz theory's range): the
    // state cannot be evaluated; the integrator retries with a smaller step.
    return false;
  }
}

}  // namespace tcopt::vehicle
