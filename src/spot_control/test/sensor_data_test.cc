// The controller's input carries no ground truth: SensorData has exactly the fields of a real
// robot's own sensors (joint encoders and torques, an IMU, foot contact switches), and the
// tracker's only input from the robot is SensorData.
#include <array>
#include <type_traits>

#include <gtest/gtest.h>

#include "spot_control/robot_interface.h"
#include "spot_control/tracker.h"

namespace spot_control {
namespace {

// Exactly six members (a structured binding of any other count does not compile), with these
// types, in this order. A new field (say a world pose) breaks this test on purpose: the change
// needs review against the rule "no ground truth in the controller" (robot_interface.h).
TEST(SensorData, HasOnlyOnBoardSensorFields) {
  SensorData s;
  auto& [time, q, v, tau, imu, foot_contact] = s;
  static_assert(std::is_same_v<std::remove_reference_t<decltype(time)>, double>);
  static_assert(std::is_same_v<std::remove_reference_t<decltype(q)>, Vector12d>);
  static_assert(std::is_same_v<std::remove_reference_t<decltype(v)>, Vector12d>);
  static_assert(std::is_same_v<std::remove_reference_t<decltype(tau)>, Vector12d>);
  static_assert(std::is_same_v<std::remove_reference_t<decltype(imu)>, ImuReading>);
  static_assert(std::is_same_v<std::remove_reference_t<decltype(foot_contact)>,
                               std::array<bool, kNumLegs>>);
  auto& [gyro, accel] = s.imu;  // body-frame rates and specific force only
  static_assert(std::is_same_v<std::remove_reference_t<decltype(gyro)>, Eigen::Vector3d>);
  static_assert(std::is_same_v<std::remove_reference_t<decltype(accel)>, Eigen::Vector3d>);
  // The size is that of the six fields: no base class or hidden member.
  struct SixFields {
    double t;
    Vector12d a, b, c;
    ImuReading i;
    std::array<bool, kNumLegs> f;
  };
  static_assert(sizeof(SensorData) == sizeof(SixFields));
  static_assert(!std::is_polymorphic_v<SensorData> && std::is_aggregate_v<SensorData>);
  EXPECT_EQ(sizeof(ImuReading), 6 * sizeof(double));
  // The tracker is driven by SensorData and the trajectory time, nothing else.
  static_assert(std::is_invocable_v<decltype(&TrajectoryTracker::update), TrajectoryTracker&,
                                    const SensorData&, double, bool>);
  struct WorldPose {
    Eigen::Isometry3d base;
  };
  static_assert(!std::is_invocable_v<decltype(&TrajectoryTracker::update), TrajectoryTracker&,
                                     const WorldPose&, double, bool>);
}

}  // namespace
}  // namespace spot_control
