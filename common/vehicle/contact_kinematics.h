#pragma once
// Where a yawed, rolled wheelset touches its rail and how its contact frame is oriented: the
// kinematic half of the creepage computation (docs/model.md Sec. 5, "Contact kinematics").

#include <Eigen/Core>

namespace tcopt::vehicle {

/// Contact point and contact frame of one wheel/rail contact, in the wheelset's track frame F
/// (x along the track, y to the left, z up).
struct ContactFrame {
  /// From the wheelset centre to the centre of the contact patch (m).
  Eigen::Vector3d lever_m = Eigen::Vector3d::Zero();
  /// Unit normal of the contact plane, the direction of the rail's normal force on the wheel.
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  /// Unit rolling direction: tangent of the wheel's rolling circle through the contact point,
  /// perpendicular to the axle and to the normal (the creepage ξx and force Fx direction).
  Eigen::Vector3d tangent_x = Eigen::Vector3d::UnitX();
  /// Unit lateral direction in the contact plane, normal × tangent_x (ξy, Fy).
  Eigen::Vector3d tangent_y = Eigen::Vector3d::UnitY();
  /// Contact lead (m): how far the patch centre lies ahead (+x) of the point where the yawed
  /// wheel's vertical plane through its axle meets the rail; ≈ σ·r·tan γ·tan ψ.
  double lead_m = 0.0;
};

/// Contact frame of a wheelset with orientation R_z(yaw)·R_x(roll) in F.
///
/// The contact geometry solves the problem without yaw: it gives, for the rolled wheelset, the
/// patch centre relative to the wheelset centre (`unyawed_lever_m`, in the axle's vertical
/// plane) and the contact angle γ (`contact_angle_rad`, sign as in contact::ContactPoint) on the
/// wheel on side `sigma` (+1 left, −1 right). Yaw turns this material point and its normal
/// with the wheelset; the contact then moves around the wheel's circle, by the angle at which
/// the wheel's normal becomes perpendicular to the rail's direction (the rail is a prism along
/// x, so its normal has no x component): the contact lead. The remaining change of the lateral
/// and vertical position with yaw is of second order and is neglected, as in the geometry.
/// Exact for any yaw below 90° minus the contact angle; otherwise the lead is left out.
ContactFrame contact_frame(double yaw_rad, double roll_rad, const Eigen::Vector3d& unyawed_lever_m,
                           double contact_angle_rad, double sigma);

/// The wheelset's yaw rotation R_z(yaw) and axle direction R_z(yaw)·R_x(roll)·e_y in F: the
/// same for all its contacts, so computed once per wheelset and pose (two sines and cosines
/// fewer per contact point).
struct WheelsetOrientation {
  Eigen::Matrix3d yaw = Eigen::Matrix3d::Identity();
  Eigen::Vector3d axle = Eigen::Vector3d::UnitY();
};
WheelsetOrientation wheelset_orientation(double yaw_rad, double roll_rad);

/// contact_frame() from a wheelset_orientation(yaw_rad, roll_rad): the same bits.
ContactFrame contact_frame(const WheelsetOrientation& orientation,
                           const Eigen::Vector3d& unyawed_lever_m, double contact_angle_rad,
                           double sigma);

/// Creepages of a contact: the wheel's and the rail's material velocities at the patch centre,
/// their difference resolved in the contact frame and divided by the speed.
struct Creepages {
  double longitudinal = 0.0;  ///< ξx (1)
  double lateral = 0.0;       ///< ξy (1)
  double spin_1pm = 0.0;      ///< φ = Ω·n / V (1/m)
};

/// @param centre_velocity_mps wheelset centre's absolute velocity, in F.
/// @param angular_velocity_radps wheelset's absolute angular velocity (spin included), in F.
/// @param rail_velocity_mps rail's material velocity at the contact (its track mass), in F.
/// @param speed_mps the speed the creepages are divided by (> 0).
Creepages creepages(const ContactFrame& frame, const Eigen::Vector3d& centre_velocity_mps,
                    const Eigen::Vector3d& angular_velocity_radps,
                    const Eigen::Vector3d& rail_velocity_mps, double speed_mps);

}  // namespace tcopt::vehicle
