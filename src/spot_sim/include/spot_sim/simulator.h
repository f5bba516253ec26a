#pragma once
/// @file
/// The simulated robot: Spot on stepping stones in Bullet (double precision), the btMultiBody
/// built from the URDF, one static convex prism per stone over a pit. Its interface is a real
/// robot's: a joint servo that executes spot_control::JointCommand (SetCommand) and sensors
/// that return spot_control::SensorData (sensors(): encoders, IMU, contact switches, with
/// noise). ground_truth() is for metrics and logs only: a controller never gets it. Bullet
/// stays behind a pimpl.

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <spot_control/robot_interface.h>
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

/// The true state after the last step (metrics and logs only).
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
  /// Per foot: max over its contact points carrying >= 5 N of |tangential| / normal force, in
  /// each point's own contact frame (a foot on a stone's edge has a tilted normal); 0 if none.
  std::array<double, kNumLegs> foot_friction_ratio{};
  /// Links of different legs touching in the last step (ContactOptions::self_collision).
  bool self_collision = false;
  std::string self_collision_links;  ///< "a / b" of the first such pair, empty if none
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

  /// Puts the robot at (base, q) with velocity v (base at rest), time 0; the servo holds (q, v)
  /// with zero gains until the first command; pending (latent) commands are dropped.
  void reset(const Eigen::Isometry3d& base, const Vector12d& q, const Vector12d& v = Vector12d::Zero());
  /// Sends a servo command, held until the next one; it takes effect after
  /// ServoOptions::command_latency. @throws std::invalid_argument if not finite or a gain < 0.
  void SetCommand(const spot_control::JointCommand& command);
  /// One physics step of options().world.time_step.
  void step();

  /// What the robot's sensors read after the last step (noise and biases of SensorOptions).
  [[nodiscard]] const spot_control::SensorData& sensors() const;
  /// The true state (metrics and logs only).
  [[nodiscard]] const RobotState& ground_truth() const;
  /// Forbidden contacts seen in the last step.
  [[nodiscard]] const std::vector<ForbiddenContact>& forbidden_contacts() const;
  [[nodiscard]] const spot_kinematics::Model& model() const;
  [[nodiscard]] const RobotInfo& robot_info() const;
  [[nodiscard]] const SimOptions& options() const;
  [[nodiscard]] const std::vector<terrain_io::Stone>& stones() const;

  /// Bullet's world transform of each body's principal inertial frame, converted to the URDF
  /// link frame (index -1 is the base): for tests of the builder against spot_kinematics FK.
  [[nodiscard]] Eigen::Isometry3d BulletLinkPose(int link) const;
  /// Bullet's mass and world-frame inertia about the CoM of each body (-1: base).
  [[nodiscard]] double BulletLinkMass(int link) const;
  [[nodiscard]] Eigen::Matrix3d BulletLinkInertiaWorld(int link) const;
  [[nodiscard]] Eigen::Vector3d BulletLinkCom(int link) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace spot_sim
