#pragma once

#include <array>

#include <Eigen/Core>
#include <string>
#include <vector>

#include "common/contact/fastsim.h"
#include "common/contact/wheel_rail_geometry.h"
#include "common/sim/ode_system.h"
#include "common/track/irregularities.h"
#include "common/vehicle/route_geometry.h"
#include "common/vehicle/state_layout.h"
#include "common/vehicle/support_graph.h"
#include "common/vehicle/track_parameters.h"
#include "common/vehicle/vehicle_topology.h"

namespace tcopt::vehicle {

/// One wheel/rail contact point as the model loaded it.
struct ContactPointOutput {
  bool active = false;              ///< penetration > 0, so the point carries load
  double normal_force_n = 0.0;      ///< N, >= 0
  double penetration_m = 0.0;       ///< normal approach δ
  double contact_angle_rad = 0.0;   ///< + when the normal pushes the wheel to the track centre
  double wheel_s_m = 0.0;           ///< on the wheel profile, from the taping line, + field side
  double rail_lateral_m = 0.0;      ///< on the rail profile, from its centre line, + field side
  double creepage_x = 0.0;          ///< longitudinal creepage ξx
  double creepage_y = 0.0;          ///< lateral creepage ξy (in the contact plane)
  double spin_1pm = 0.0;            ///< spin creepage φ, 1/m
  double creep_force_x_n = 0.0;     ///< tangential force on the wheel, rolling direction
  double creep_force_y_n = 0.0;     ///< tangential force on the wheel, lateral in the contact plane
  double frictional_power_w = 0.0;  ///< V·(−Fx ξx − Fy ξy − Mz φ), W
  double semi_axis_a_m = 0.0;       ///< Hertz semi-axis in the rolling direction
  double semi_axis_b_m = 0.0;       ///< Hertz semi-axis across
  double lead_m = 0.0;              ///< contact lead: patch centre ahead of the axle's plane, m
};

/// One wheel: its contact points and the resultant the rail exerts on it, in the wheelset's
/// track frame.
struct WheelOutput {
  std::array<ContactPointOutput, contact::kMaxContactsPerWheel> points{};
  double lateral_force_y_n = 0.0;   ///< Y: guiding force on the rail, + towards the field side
  double vertical_force_q_n = 0.0;  ///< Q: vertical wheel load, + pressing the rail down
  /// Y/Q (0 when Q <= 0).
  double y_over_q() const {
    return vertical_force_q_n > 0.0 ? lateral_force_y_n / vertical_force_q_n : 0.0;
  }
};

/// Everything the model computes at one state besides the derivatives, for outputs,
/// quality functions and derailment checks.
struct ModelOutputs {
  /// [wheelset k, in wheelset order][side 0 left, 1 right]
  std::vector<std::array<WheelOutput, 2>> wheels;
  /// [wheelset k]: its lateral displacement relative to the centre of its rails (m), the
  /// irregularities' alignment included (the flange's reach, docs/model.md Sec. 6).
  std::vector<double> relative_lateral_m;
  /// Lateral acceleration of an accelerometer on the car body at its centre of gravity,
  /// along the body's y axis (specific force: gravity and the quasi-static part included).
  double body_lateral_specific_force_mps2 = 0.0;
  double body_arc_length_m = 0.0;  ///< s of the car body's frame
};

/// Settings of the model that are not vehicle or track parameters.
struct ModelOptions {
  /// Speed of travel, m/s, >= 0 (0 gives the model at rest).
  double speed_mps = 45.0;
  /// Arc length of the car body's frame at t = 0, m.
  double start_arc_length_m = 0.0;
  /// FASTSIM grid.
  contact::FastsimOptions fastsim;
  /// Gravitational acceleration g, m/s², finite and > 0: the weight of every body, the
  /// suspension's static preload and the cant's lateral component all scale with it.
  double gravity_mps2 = track::kStandardGravity;
  /// The rails' irregularities (docs/model.md "Track irregularities"), or none: the rails at
  /// their design position. Must outlive the model.
  const track::Irregularities* irregularities = nullptr;
};

/// The vehicle–track model of docs/model.md as a first-order ODE, assembled from the vehicle's
/// topology (state layout in state_layout.h). Holds references to its inputs, which must
/// outlive it.
class VehicleTrackModel final : public sim::OdeSystem {
 public:
  /// Throws InputError for invalid parameters or options.
  VehicleTrackModel(const VehicleTopology& vehicle, const TrackParameters& track,
                    const contact::WheelRailGeometry& contact, const RouteGeometry& route,
                    const ModelOptions& options);

  std::size_t size() const override { return layout_.size(); }
  const StateLayout& layout() const { return layout_; }
  const VehicleTopology& vehicle() const { return vehicle_; }
  bool derivatives(double t_s, const double* y, double* ydot) override;

  /// As derivatives(), also filling `outputs`. Returns false when the state cannot be
  /// evaluated (non-finite, or the wheelsets outside the contact geometry's range).
  bool evaluate(double t_s, const double* y, double* ydot, ModelOutputs* outputs) const;

  /// Static equilibrium at t = 0 with all velocities zero (in a circle: steady curving):
  /// positions and spin perturbations solved by Newton's method so that every acceleration
  /// vanishes: from a guess for level straight track where the start is one, else (or when
  /// Newton alone fails) after dynamic relaxation. Returns the state; throws
  /// std::runtime_error if none is found.
  std::vector<double> equilibrium_state() const;

  /// The exact bytes equilibrium_state() depends on: the whole vehicle topology and track
  /// parameters, the contact geometry's profiles and set-up, speed, gravity, the FASTSIM
  /// grid and the route's geometry at every body's frame at t = 0 (not the start's arc length
  /// itself, so runs that all start on straight track share one key). Two models with equal
  /// keys have bit for bit the same equilibrium (sim::cached_equilibrium_state()).
  std::string equilibrium_key() const;

  /// Axle-centre height above the top of rail of the centred wheelset (m), the reference of
  /// the wheelsets' vertical coordinates.
  double wheelset_rest_height_m() const { return rest_height_m_; }
  /// Rolling radius of the centred wheelset (m): its nominal spin is v / this.
  double rest_rolling_radius_m() const { return rest_radius_m_; }
  const ModelOptions& options() const { return options_; }
  /// Largest |lateral displacement of a wheelset relative to its rails| the contact geometry
  /// accepts (m).
  static constexpr double kMaxRelativeLateral_m = 0.03;

 private:
  // One evaluate()'s terms (model_terms.h), each computed by one of the functions below.
  struct BodyMotion;
  struct BodyWrenches;
  struct ContactLoads;
  // model_kinematics.cc: every body's track frame at s_body_m + x and its motion relative to
  // it.
  void body_motion(double s_body_m, const double* y, BodyMotion& m) const;
  // model_suspension.cc: the elements' spring, damper and preload wrenches on their bodies.
  void suspension_wrenches(const BodyMotion& m, BodyWrenches& w) const;
  // model_contact.cc: the rails' forces on wheelset i and its wheels' on the track; false
  // when its pose is outside the range of the contact geometry.
  bool wheelset_contact(std::size_t i, double t_s, const double* y, const BodyMotion& m,
                        ContactLoads& c, ModelOutputs* out) const;
  // model_equations.cc: the accelerations of the rigid bodies, the wheelsets and the track
  // masses.
  void rigid_body_equations(double s_body_m, const BodyMotion& m, const BodyWrenches& w,
                            double* ydot, ModelOutputs* out) const;
  void wheelset_equations(const BodyMotion& m, const BodyWrenches& w, const ContactLoads& c,
                          double* ydot) const;
  void track_equations(const double* y, const ContactLoads& c, double* ydot) const;

  // model_equilibrium.cc: Newton's method on positions and spin perturbations from `y`
  // (velocities zero); true when every acceleration is below 1e-6.
  bool newton_equilibrium(std::vector<double>& y) const;

  // Contact forces of one wheelset, remembered for the inputs they were computed from: time
  // and the wheelset's and its track's 13 coordinates, compared bit for bit, so a hit gives
  // exactly what a fresh computation would. The wheels' outputs are remembered too, so an
  // evaluation that asks for outputs (the simulation's QF quadratures ask at every one) is
  // answered from the cache as well.
  using ContactKey = std::array<double, 14>;
  struct ContactCacheEntry {
    ContactKey key{};
    bool valid = false;
    std::array<double, 9> wrench{};  // force and moment on the wheelset, force on the track
    std::array<WheelOutput, 2> wheels{};
  };
  const ContactCacheEntry* contact_cache_lookup(std::size_t wheelset, const ContactKey& key) const;
  void contact_cache_store(std::size_t wheelset, const ContactKey& key,
                           const std::array<double, 9>& wrench,
                           const std::array<WheelOutput, 2>& wheels) const;

  // Element geometry in each end's own axes and its constants, from the topology.
  struct ElementTerms {
    Eigen::Vector3d arm_upper, arm_lower;  // attachment from each body's reference point
    Eigen::Vector3d stiffness, damping;
    Eigen::Vector3d rotational_stiffness, rotational_damping;
    bool rotational = false;
    double preload_n = 0.0;
  };

  const VehicleTopology& vehicle_;
  StateLayout layout_;
  StaticLoads loads_;
  std::vector<ElementTerms> elements_;
  std::vector<std::size_t> wheelset_of_body_;  // body index -> wheelset index
  const TrackParameters& track_;
  const contact::WheelRailGeometry& contact_;
  const RouteGeometry& route_;
  ModelOptions options_;
  double rest_height_m_ = 0.0;
  double rest_radius_m_ = 0.0;
  double contact_modulus_pa_ = 0.0;
  double shear_modulus_pa_ = 0.0;
  // [wheelset][0: the entry found again most recently, 1: the latest computed]. Makes
  // evaluate() unsafe to call from two threads on one model at once.
  mutable std::vector<std::array<ContactCacheEntry, 2>> contact_cache_;
  // Per body, its track frame's motion at the arc length where it was last computed: the
  // Jacobian's difference quotients and the Newton iterations of a step evaluate the model
  // again and again at one time. A pure function of the arc length (the route, speed and
  // gravity are the model's), compared bit for bit.
  struct FrameCacheEntry {
    double s_m = 0.0;
    bool valid = false;
    track::FrameMotion motion;
  };
  const track::FrameMotion& frame_at(std::size_t body, double s_m) const;
  mutable std::vector<FrameCacheEntry> frame_cache_;
};

}  // namespace tcopt::vehicle
