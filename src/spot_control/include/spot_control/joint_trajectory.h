#pragma once
/// @file
/// The reference the simulator tracks: joint positions and velocities over time, with optional
/// planned base pose, per-foot contact forces and contact schedule, and the planned footholds
/// used by the landing metrics. Built from a gait (gait_trajectory.h) or, later, read from
/// spot_wbc's trajectory file (per knot t, q, v, contact forces, CoM, plus a 1 kHz resampling:
/// its dense part maps one-to-one onto these fields).

#include <array>
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <spot_kinematics/model.h>

namespace spot_control {

using spot_kinematics::Leg;

/// A foot that should land: the swing of `leg` ends at `touchdown_time` on `contact`.
struct PlannedFoothold {
  Leg leg = Leg::kFrontLeft;
  double touchdown_time = 0.0;   ///< s
  Eigen::Vector3d contact = Eigen::Vector3d::Zero();  ///< planned ground contact point, world
  int stance_index = -1;         ///< gait stance it belongs to (-1 if unknown)
};

/// One sample of the reference.
struct TrajectorySample {
  spot_kinematics::Vector12d q = spot_kinematics::Vector12d::Zero();
  spot_kinematics::Vector12d v = spot_kinematics::Vector12d::Zero();
  std::optional<Eigen::Isometry3d> base;                          ///< if the trajectory has one
  std::optional<std::array<Eigen::Vector3d, 4>> contact_force;    ///< force ON each foot, world
  std::optional<std::array<bool, 4>> in_contact;
};

/// Knots t_0 < t_1 < ... (s). q and v have one entry per knot; base, contact_force and
/// in_contact are empty or have one entry per knot. sample(t) interpolates q with cubic Hermite
/// splines through (q, v), v linearly (so v is the derivative of q only up to O(dt^2)), base
/// position linearly and orientation by slerp, forces linearly; in_contact is the value of the
/// knot at or before t. Outside [t_0, t_N] the end knots are held (v = 0 beyond the ends).
struct JointTrajectory {
  std::vector<double> t;
  std::vector<spot_kinematics::Vector12d> q;
  std::vector<spot_kinematics::Vector12d> v;
  std::vector<Eigen::Isometry3d> base;
  std::vector<std::array<Eigen::Vector3d, 4>> contact_force;
  std::vector<std::array<bool, 4>> in_contact;
  std::vector<PlannedFoothold> footholds;  ///< in time order
  /// The final stance's contact points (FL, FR, RL, RR): the goal of the run.
  std::optional<std::array<Eigen::Vector3d, 4>> final_feet;

  /// @throws std::invalid_argument "... expected N, got M" on size mismatches, fewer than one
  ///   knot, non-increasing times or non-finite values.
  void validate() const;
  [[nodiscard]] double start_time() const { return t.front(); }
  [[nodiscard]] double end_time() const { return t.back(); }
  [[nodiscard]] std::size_t size() const { return t.size(); }
  /// @pre validate() passed.
  [[nodiscard]] TrajectorySample sample(double time) const;
};

}  // namespace spot_control
