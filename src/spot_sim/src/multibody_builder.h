#pragma once
// Internal: urdfdom -> btMultiBody. Bullet types live here and in the .cc files only.

#include <memory>
#include <string>
#include <vector>

#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>

#include "spot_sim/robot_info.h"

namespace spot_sim::internal {

/// Parses the URDF text into the description the multibody is built from (no Bullet yet).
/// The joints listed in joint_order become Bullet links 0..n-1 in that order (each joint's parent
/// body must come earlier); every other movable joint is an error; fixed joints are merged into
/// their parent (mass, inertia by the parallel-axis theorem, collision shapes).
/// @throws std::runtime_error naming the link or joint that cannot be used.
RobotInfo DescribeUrdf(const std::string& urdf_xml, const std::vector<std::string>& joint_order);

/// Owns the Bullet objects of the robot. The multibody's base/link frames are the principal
/// inertial frames (CoM + principal axes) of the bodies, as Bullet requires; base_inertial /
/// link_inertial[i] give that frame in the URDF link frame.
struct BuiltMultiBody {
  RobotInfo info;
  std::unique_ptr<btMultiBody> body;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;  // children first, compounds after
  std::unique_ptr<btMultiBodyLinkCollider> base_collider;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> link_colliders;
  std::vector<std::unique_ptr<btMultiBodyJointLimitConstraint>> limits;
  btTransform base_inertial;               // in the base's URDF frame
  std::vector<btTransform> link_inertial;  // in each link's URDF frame
  ~BuiltMultiBody();
};

/// Builds the btMultiBody (floating base, revolute links, URDF masses and inertias, compound
/// collision shapes, joint-limit constraints). Colliders and constraints are NOT yet in a world.
std::unique_ptr<BuiltMultiBody> BuildMultiBody(const RobotInfo& info);

btTransform ToBt(const Eigen::Isometry3d& t);
Eigen::Isometry3d FromBt(const btTransform& t);
inline btVector3 ToBt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
inline Eigen::Vector3d FromBt(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

}  // namespace spot_sim::internal
