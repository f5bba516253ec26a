// PostureFeedback: the joint references of the posture feedback at a swing -> stance switch.
#include <gtest/gtest.h>
#include <spot_kinematics/data.h>
#include <spot_kinematics/inverse_kinematics.h>
#include <spot_kinematics/kinematics.h>

#include "spot_control/posture_feedback.h"
#include "test_util.h"

namespace spot_control {
namespace {
using spot_kinematics::Vector12d;

using test::model;

class PostureSwitch : public ::testing::Test {
 protected:
  void SetUp() override {
    opt_.filter_time = kPeriod;  // no low-pass: the filtered error is the error
    for (int l = 0; l < 4; ++l) q_.segment<3>(3 * l) << 0.0, 1.04, -1.8;  // nominal stance
    planned_.translation() = Eigen::Vector3d(0.1, 0.0, 0.46);
    measured_ = planned_;
    measured_.translation().y() += 0.02;  // the body 2 cm off toward the left after a swing
    feet_ = spot_kinematics::FootPositions(model(), data_, planned_, q_);
  }
  TrajectorySample sample(bool front_left_in_contact) const {
    TrajectorySample s;
    s.q = q_;
    s.base = planned_;
    s.in_contact = std::array<bool, 4>{front_left_in_contact, true, true, true};
    return s;
  }
  /// Front-left joints of the IK of its reference foot from the body pose `body`.
  Eigen::Vector3d IkFrom(const Eigen::Isometry3d& body) const {
    const auto r = spot_kinematics::LegInverseKinematics(model(), spot_kinematics::Leg::kFrontLeft,
                                                         body.inverse() * feet_[0]);
    EXPECT_TRUE(r.is_success());
    return r.q;
  }
  static constexpr double kPeriod = 0.001;
  PostureOptions opt_;
  Vector12d q_ = Vector12d::Zero();
  Eigen::Isometry3d planned_ = Eigen::Isometry3d::Identity(), measured_;
  spot_kinematics::Data data_{model()};
  std::array<Eigen::Vector3d, 4> feet_{};
};

TEST_F(PostureSwitch, LandingLegStartsFromTheTouchdownPoseHoldsItAndBlendsToTheCommand) {
  PostureFeedback pf(model(), opt_, kPeriod);
  // Swinging (since t = -0.5, longer than the blend of the lift-off): the foot target from the
  // measured body pose.
  TrajectorySample s = sample(false);
  pf.apply(-0.5, measured_, s);
  s = sample(false);
  pf.apply(0.0, measured_, s);
  const Eigen::Vector3d q_swing = s.q.head<3>();
  EXPECT_LT((q_swing - IkFrom(measured_)).norm(), 1e-9);
  // Touchdown: the reference does not jump ...
  s = sample(true);
  pf.apply(kPeriod, measured_, s);
  EXPECT_LT((s.q.head<3>() - q_swing).norm(), 1e-9);
  // ... and does not follow the body if it keeps moving (here 1 cm more): the pose at touchdown
  // is held (min-jerk: 2e-7 of the blend after 1 ms).
  Eigen::Isometry3d moved = measured_;
  moved.translation().y() += 0.01;
  s = sample(true);
  pf.apply(2 * kPeriod, moved, s);
  EXPECT_LT((s.q.head<3>() - q_swing).norm(), 1e-5);
  // After posture_blend_time: the stance rule, the planned pose moved by posture_gain x the
  // error (planned - measured), with the body back at measured_.
  s = sample(true);
  pf.apply(kPeriod + opt_.blend_time, measured_, s);
  Eigen::Isometry3d cmd = planned_;
  cmd.translation() += opt_.gain * (planned_.translation() - measured_.translation());
  const Eigen::Vector3d q_stance = IkFrom(cmd);
  EXPECT_LT((s.q.head<3>() - q_stance).norm(), 1e-9);
  // The jump the blend removes: a 3 cm body error is > 0.05 rad at the hip_x.
  EXPECT_GT((q_stance - q_swing).cwiseAbs().maxCoeff(), 0.05);
  // The other legs, in stance throughout, follow the stance rule at every update.
  EXPECT_LT((s.q.segment<3>(3) -
             spot_kinematics::LegInverseKinematics(model(), spot_kinematics::Leg::kFrontRight,
                                                   cmd.inverse() * feet_[1]).q).norm(), 1e-9);
}

TEST_F(PostureSwitch, WithoutBlendTheLandingLegSwitchesAtOnce) {
  opt_.blend_time = 0.0;
  PostureFeedback pf(model(), opt_, kPeriod);
  TrajectorySample s = sample(false);
  pf.apply(0.0, measured_, s);
  EXPECT_LT((s.q.head<3>() - IkFrom(measured_)).norm(), 1e-9);  // lift-off: at once too
  s = sample(true);
  pf.apply(kPeriod, measured_, s);
  Eigen::Isometry3d cmd = planned_;
  cmd.translation() += opt_.gain * (planned_.translation() - measured_.translation());
  EXPECT_LT((s.q.head<3>() - IkFrom(cmd)).norm(), 1e-9);
}

TEST_F(PostureSwitch, OffOrWithoutBasePoseLeavesTheReference) {
  opt_.enabled = false;
  PostureFeedback off(model(), opt_, kPeriod);
  TrajectorySample s = sample(true);
  off.apply(0.0, measured_, s);
  EXPECT_EQ(s.q, q_);
  opt_.enabled = true;
  PostureFeedback on(model(), opt_, kPeriod);
  s.base.reset();
  on.apply(0.0, measured_, s);
  EXPECT_EQ(s.q, q_);
}

}  // namespace
}  // namespace spot_control
