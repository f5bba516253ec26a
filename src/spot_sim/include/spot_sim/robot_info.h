#pragma once
/// @file
/// What the btMultiBody builder made of the URDF (no Bullet types): one entry per multibody link.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace spot_sim {

/// One collision primitive, in the URDF frame of the link that owns it after merging.
struct CollisionPrimitive {
  enum class Type { kBox, kCylinder, kSphere };
  Type type = Type::kSphere;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< box: full extents; cylinder: (r, r, length
                                                   ///< along z); sphere: (r, r, r)
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< in the owner link's URDF frame
  std::string from_link;  ///< URDF link that declared it (a merged fixed child, or the link)
};

/// A rigid body of the multibody: the floating base (index -1) or a revolute-joint link.
struct BuiltLink {
  std::string name;         ///< URDF link name
  std::string joint;        ///< URDF joint to the parent (empty for the base)
  int index = -1;           ///< Bullet link index (= q index for joints); -1 for the base
  int parent = -1;          ///< Bullet parent index (-1: base)
  double mass = 0.0;        ///< kg, URDF mass (+ merged fixed children)
  Eigen::Vector3d com = Eigen::Vector3d::Zero();  ///< CoM in the link's URDF frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  ///< about the CoM, in the URDF link frame
  Eigen::Vector3d principal_inertia = Eigen::Vector3d::Zero();  ///< what Bullet gets (diagonal)
  Eigen::Matrix3d principal_axes = Eigen::Matrix3d::Identity();  ///< columns, in the URDF frame
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();  ///< joint axis in the URDF link frame
  Eigen::Isometry3d joint_origin = Eigen::Isometry3d::Identity();  ///< joint frame (= this link's
                                   ///< URDF frame at q = 0) in the parent body's URDF frame
  double lower = 0.0, upper = 0.0, effort = 0.0, velocity = 0.0;  ///< URDF <limit>
  std::vector<std::string> merged_links;  ///< fixed-joint children merged into this body
  std::vector<CollisionPrimitive> collisions;
};

struct RobotInfo {
  int urdf_links = 0;           ///< links in the URDF file
  int urdf_revolute_joints = 0;
  int urdf_fixed_joints = 0;
  BuiltLink base;
  std::vector<BuiltLink> links;  ///< Bullet link order = joint order requested (q order)
  double total_mass = 0.0;
};

}  // namespace spot_sim
