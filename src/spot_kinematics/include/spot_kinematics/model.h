#pragma once
/// @file
/// Spot's constant description (Pinocchio-style Model), loaded at run time from the URDF.

#include <array>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace spot_kinematics {

/// Legs in the order used everywhere in this package (q, feet, Jacobians).
enum class Leg : int { kFrontLeft = 0, kFrontRight = 1, kRearLeft = 2, kRearRight = 3 };

inline constexpr int kNumLegs = 4;
inline constexpr int kNumJoints = 12;  ///< nq = 3 joints per leg
/// nv: generalized velocity v = [base linear velocity of the base origin in world (3),
/// base angular velocity in world (3), joint rates (12)].
inline constexpr int kNv = 18;

using Vector12d = Eigen::Matrix<double, kNumJoints, 1>;
using Vector18d = Eigen::Matrix<double, kNv, 1>;
using Matrix3x18d = Eigen::Matrix<double, 3, kNv>;
using Matrix6x18d = Eigen::Matrix<double, 6, kNv>;

/// "front_left", "front_right", "rear_left", "rear_right".
[[nodiscard]] std::string_view LegName(Leg leg);
/// Inverse of LegName(); throws std::invalid_argument for an unknown name.
[[nodiscard]] Leg LegFromName(std::string_view name);
[[nodiscard]] constexpr int LegIndex(Leg leg) { return static_cast<int>(leg); }
[[nodiscard]] constexpr bool IsLeftLeg(Leg leg) {
  return leg == Leg::kFrontLeft || leg == Leg::kRearLeft;
}
[[nodiscard]] constexpr bool IsFrontLeg(Leg leg) {
  return leg == Leg::kFrontLeft || leg == Leg::kFrontRight;
}
inline constexpr std::array<Leg, kNumLegs> kAllLegs = {Leg::kFrontLeft, Leg::kFrontRight,
                                                       Leg::kRearLeft, Leg::kRearRight};

/// Thrown when a URDF cannot be read or does not describe Spot as this package expects.
class UrdfError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One rigid body of the tree and the joint that connects it to its parent.
struct Body {
  std::string name;           ///< URDF link name
  int parent = -1;            ///< index into Model::bodies; -1 for the floating base
  std::string joint_name;     ///< URDF joint name (empty for the base)
  Eigen::Isometry3d placement = Eigen::Isometry3d::Identity();  ///< joint frame in parent frame
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();  ///< unit joint axis in this body's frame
  int q_index = -1;           ///< index into q (-1 for the base)
  double mass = 0.0;          ///< kg
  Eigen::Vector3d com = Eigen::Vector3d::Zero();        ///< CoM in this body's frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();    ///< rotational inertia about the CoM,
                                                        ///< expressed in this body's frame
};

/// Per-leg kinematic constants read from the URDF joint origins (all in metres).
struct LegGeometry {
  Eigen::Vector3d hip_x_origin;  ///< hip_x joint origin in the body frame
  Eigen::Vector3d hip_y_origin;  ///< hip_y joint origin in the hip frame
  Eigen::Vector3d knee_origin;   ///< knee joint origin in the upper-leg frame
  Eigen::Vector3d foot_offset;   ///< foot (sphere centre) in the lower-leg frame
  std::array<int, 3> bodies{};   ///< indices of hip, upper-leg, lower-leg bodies
  // Derived once at load from the four origins above (the IK's constants, SPOT_NOTES sec. 6):
  double l1 = 0.0;  ///< leg-plane offset hip_y_origin.y + knee_origin.y + foot_offset.y (m)
  double l2 = 0.0;  ///< |knee_origin| in the sagittal plane, 0.32147 m for Spot
  double l3 = 0.0;  ///< |foot_offset| in the sagittal plane, 0.3365 m for Spot
  /// atan2(knee.x, knee.z) - atan2(foot.x, foot.z): the knee angle of the stretched leg,
  /// -delta = -0.0779 rad for Spot.
  double knee_angle_offset = 0.0;
};

/// The constant description of Spot. Build it with LoadModel() / ParseModel().
/// Invariants (checked once at load): 13 bodies (base + 4 x hip, upper leg, lower leg), joints
/// hip_x (axis +x), hip_y (+y), knee (+y) per leg with identity-rotation origins, positive
/// masses, physically valid inertias, finite limits with lower < upper, one foot sphere per leg.
struct Model {
  std::string name;
  std::vector<Body> bodies;                        ///< bodies[0] is the floating base
  std::array<std::string, kNumJoints> joint_names;  ///< q order: FL, FR, RL, RR x (hx, hy, kn)
  std::array<int, kNumJoints> joint_body{};         ///< body index moved by each q entry
  Vector12d q_lower, q_upper;                       ///< rad
  Vector12d effort_limit;                           ///< N m
  Vector12d velocity_limit;                         ///< rad/s
  std::array<LegGeometry, kNumLegs> legs;
  double foot_radius = 0.0;  ///< radius of the foot collision sphere (m)
  double total_mass = 0.0;   ///< kg

  [[nodiscard]] static constexpr int nq() { return kNumJoints; }
  [[nodiscard]] static constexpr int nv() { return kNv; }
  [[nodiscard]] const LegGeometry& leg(Leg l) const { return legs[LegIndex(l)]; }
  /// Index of a joint in q, or -1.
  [[nodiscard]] int JointIndex(std::string_view joint_name) const;
};

/// Parses URDF text. @throws UrdfError with the parser's message or the violated invariant.
[[nodiscard]] Model ParseModel(const std::string& urdf_xml);
/// Reads and parses a URDF file. @throws UrdfError if the file cannot be read or is invalid.
[[nodiscard]] Model LoadModel(const std::string& path);
/// The installed share/spot_kinematics/urdf/spot.urdf if it exists, else the source-tree copy.
[[nodiscard]] std::string DefaultUrdfPath();
/// LoadModel(DefaultUrdfPath()).
[[nodiscard]] Model LoadDefaultModel();

}  // namespace spot_kinematics
