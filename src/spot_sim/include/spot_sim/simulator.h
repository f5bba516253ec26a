#pragma once
/// @file
/// Spot on stepping stones in Bullet (double precision): the btMultiBody built from the URDF,
/// one static convex prism per stone over a pit, joint PD control. Bullet stays behind a pimpl.

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <spot_kinematics/model.h>
#include <terrain_io/stone.h>

#include "spot_sim/robot_info.h"
#include "spot_sim/sim_options.h"

namespace spot_sim {

using spot_kinematics::kNumJoints;
using spot_kinematics::kNumLegs;
using spot_kinematics::Vector12d;

/// A contact of the robot that is not a foot on a stone: any body/leg contact, or a foot on the
/// pit floor.
struct ForbiddenContact {
  std::string link;      ///< URDF link name (the foot link if the foot touched the pit floor)
  int stone = -1;        ///< stone index, -1 for the pit floor
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< world, on the robot
};

/// Measured state after the last step.
struct RobotState {
  double time = 0.0;                                  ///< s since reset()
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();  ///< URDF base (body) frame in world
  Eigen::Vector3d base_linear_velocity = Eigen::Vector3d::Zero();   ///< of the base origin, world
  Eigen::Vector3d base_angular_velocity = Eigen::Vector3d::Zero();  ///< world
  Vector12d q = Vector12d::Zero();                    ///< spot_kinematics q order
  Vector12d v = Vector12d::Zero();
  Vector12d tau = Vector12d::Zero();                  ///< joint torques applied in the last step
  std::array<Eigen::Vector3d, kNumLegs> foot_position{};  ///< sphere centres, world
  std::array<bool, kNumLegs> foot_contact{};          ///< touching a stone
  std::array<int, kNumLegs> foot_stone{};             ///< stone index touched, -1 none
  std::array<Eigen::Vector3d, kNumLegs> foot_force{}; ///< contact force on the foot (N), world
};

class Simulator {
 public:
  /// Loads the URDF (options.urdf_path or the installed one) twice: with spot_kinematics (model())
  /// and with the btMultiBody builder; builds the world with one prism per stone.
  /// @throws spot_kinematics::UrdfError / std::runtime_error if the URDF cannot be used,
  ///   std::invalid_argument for non-positive time step or negative gains.
  Simulator(const std::vector<terrain_io::Stone>& stones, const SimOptions& options = {});
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  /// Puts the robot at (base, q) with velocity v (base at rest), time 0, reference = (q, v, 0).
  void reset(const Eigen::Isometry3d& base, const Vector12d& q, const Vector12d& v = Vector12d::Zero());
  /// Sets the PD reference held until the next call. @throws std::invalid_argument if not finite.
  void setReference(const Vector12d& q_ref, const Vector12d& v_ref,
                    const Vector12d& tau_ff = Vector12d::Zero());
  /// One physics step of options().world.time_step.
  void step();

  [[nodiscard]] const RobotState& state() const;
  /// Forbidden contacts seen in the last step.
  [[nodiscard]] const std::vector<ForbiddenContact>& forbiddenContacts() const;
  [[nodiscard]] const spot_kinematics::Model& model() const;
  [[nodiscard]] const RobotInfo& robotInfo() const;
  [[nodiscard]] const SimOptions& options() const;
  [[nodiscard]] const std::vector<terrain_io::Stone>& stones() const;

  /// Bullet's world transform of each body's principal inertial frame, converted to the URDF
  /// link frame (index -1 is the base): for tests of the builder against spot_kinematics FK.
  [[nodiscard]] Eigen::Isometry3d bulletLinkPose(int link) const;
  /// Bullet's mass and world-frame inertia about the CoM of each body (-1: base).
  [[nodiscard]] double bulletLinkMass(int link) const;
  [[nodiscard]] Eigen::Matrix3d bulletLinkInertiaWorld(int link) const;
  [[nodiscard]] Eigen::Vector3d bulletLinkCom(int link) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace spot_sim
