#pragma once
/// @file
/// Between the stage libraries' types and the ROS 2 messages (internal to spot_bridge).
/// Times: the robot's clock in seconds <-> builtin_interfaces/Time (nanoseconds, rounded).

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <builtin_interfaces/msg/Time.h>
#include <nav_msgs/msg/Odometry.h>
#include <nav_msgs/msg/Path.h>
#include <sensor_msgs/msg/Imu.h>
#include <sensor_msgs/msg/JointState.h>
#include <spot_gcs_msgs/msg/FootContacts.h>
#include <spot_gcs_msgs/msg/FootstepPlan.h>
#include <spot_gcs_msgs/msg/JointCommand.h>
#include <spot_gcs_msgs/msg/ReferenceTrajectory.h>
#include <spot_gcs_msgs/msg/RunRecord.h>
#include <spot_gcs_msgs/msg/SteppingStones.h>
#include <trajectory_msgs/msg/JointTrajectory.h>

#include <footstep_planner/footstep_plan.h>
#include <spot_control/joint_trajectory.h>
#include <spot_control/robot_interface.h>
#include <spot_kinematics/gait.h>
#include <spot_kinematics/model.h>
#include <terrain_io/terrain.h>

namespace spot_bridge {

builtin_interfaces::msg::Time ToTime(double seconds);
double FromTime(const builtin_interfaces::msg::Time& t);
/// The stamp's nanoseconds since 0 (exact comparisons of sample stamps).
long long Nanoseconds(const builtin_interfaces::msg::Time& t);

/// The foot names in FL, FR, RL, RR order (spot_kinematics::LegName).
std::vector<std::string> FootNames();

spot_gcs_msgs::msg::SteppingStones ToMsg(const terrain_io::Terrain& terrain);
/// @throws terrain_io::TerrainError (ValidateTerrain) if the message is not a valid terrain.
terrain_io::Terrain FromMsg(const spot_gcs_msgs::msg::SteppingStones& m);

/// plan.steps refer to stones of `terrain` (the terrain it was planned on).
spot_gcs_msgs::msg::FootstepPlan ToMsg(const footstep_planner::FootstepPlan& plan,
                                       const terrain_io::Terrain& terrain);
/// The front feet's path in the plan (left: true), z the stone tops, for generic viewers.
nav_msgs::msg::Path FrontFootPath(const spot_gcs_msgs::msg::FootstepPlan& plan, bool left);
/// As spot_kinematics::ParsePlan does with the plan file. @throws std::invalid_argument if the
/// plan has no steps or a bad "moved".
spot_kinematics::PairPlan ToPairPlan(const spot_gcs_msgs::msg::FootstepPlan& m);

spot_gcs_msgs::msg::ReferenceTrajectory ToMsg(const spot_control::JointTrajectory& traj,
                                              const spot_kinematics::Model& model);
/// @throws std::invalid_argument (JointTrajectory::validate or a size mismatch).
spot_control::JointTrajectory FromMsg(const spot_gcs_msgs::msg::ReferenceTrajectory& m);
/// The joint part for generic tools (trajectory_msgs/JointTrajectory, one point per knot).
trajectory_msgs::msg::JointTrajectory ToJointTrajectory(const spot_control::JointTrajectory& traj,
                                                       const spot_kinematics::Model& model);

/// One sensor sample as the three messages a ROS 2 robot publishes (all stamped s.time).
struct SensorMsgs {
  sensor_msgs::msg::JointState joints;
  sensor_msgs::msg::Imu imu;
  spot_gcs_msgs::msg::FootContacts contacts;
};
void ToMsgs(const spot_control::SensorData& s, const spot_kinematics::Model& model, SensorMsgs& out);
/// @throws std::invalid_argument naming the field if the messages do not form one sample of
///   this robot (sizes, names, stamps).
spot_control::SensorData FromMsgs(const sensor_msgs::msg::JointState& joints,
                                  const sensor_msgs::msg::Imu& imu,
                                  const spot_gcs_msgs::msg::FootContacts& contacts,
                                  const spot_kinematics::Model& model);

void ToMsg(const spot_control::JointCommand& c, double stamp, const spot_kinematics::Model& model,
           spot_gcs_msgs::msg::JointCommand& out);
/// The command, or the reason it is rejected (wrong joint names or array sizes, a value not
/// finite, a negative gain): what the robot checks before it touches its servo.
std::optional<spot_control::JointCommand> FromMsg(const spot_gcs_msgs::msg::JointCommand& m,
                                                  const spot_kinematics::Model& model,
                                                  std::string* why);

nav_msgs::msg::Odometry ToOdometry(double stamp, const Eigen::Isometry3d& base,
                                   const Eigen::Vector3d& linear_velocity_world,
                                   const Eigen::Vector3d& angular_velocity_world,
                                   const std::string& frame, const std::string& child_frame);

/// The referee's record of a run: sim.csv's text (a header line, then rows of numbers, "nan"
/// allowed) and sim_summary.json's, stamped with the run's end.
/// @throws std::invalid_argument naming the line if the CSV is not such a table.
spot_gcs_msgs::msg::RunRecord ToRunRecord(const std::string& csv, const std::string& summary_json, double stamp);
/// sim.csv's text of a record (every value with 9 significant digits, as spot_sim writes it).
/// @throws std::invalid_argument if values is not rows x columns or there are no columns.
std::string RunRecordCsv(const spot_gcs_msgs::msg::RunRecord& m);

}  // namespace spot_bridge
