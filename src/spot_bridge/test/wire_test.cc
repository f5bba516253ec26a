// The wire format (ROS 2's names and CDR), the conversions, the robot's command check, and
// reliable delivery under packet loss.
#include <cmath>
#include <limits>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/common/SerializedPayload.h>
#include <fastrtps/attributes/LibrarySettingsAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <gtest/gtest.h>
#include <nav_msgs/msg/OdometryPubSubTypes.h>
#include <sensor_msgs/msg/ImuPubSubTypes.h>
#include <sensor_msgs/msg/JointStatePubSubTypes.h>
#include <spot_control/gait_trajectory.h>
#include <spot_gcs_msgs/msg/JointCommandPubSubTypes.h>
#include <spot_gcs_msgs/msg/SteppingStonesPubSubTypes.h>
#include <spot_kinematics/model.h>
#include <terrain_io/terrain_generator.h>

#include "convert.h"
#include <terrain_io/terrain_family.h>
#include "dds.h"
#include "test_util.h"

using namespace spot_bridge;

TEST(Wire, RosTypeAndTopicNames) {
  EXPECT_EQ(sensor_msgs::msg::JointStatePubSubType().getName(), std::string("sensor_msgs::msg::dds_::JointState_"));
  EXPECT_EQ(sensor_msgs::msg::ImuPubSubType().getName(), std::string("sensor_msgs::msg::dds_::Imu_"));
  EXPECT_EQ(nav_msgs::msg::OdometryPubSubType().getName(), std::string("nav_msgs::msg::dds_::Odometry_"));
  EXPECT_EQ(spot_gcs_msgs::msg::JointCommandPubSubType().getName(), std::string("spot_gcs_msgs::msg::dds_::JointCommand_"));
  EXPECT_EQ(DdsTopicName("/joint_states"), "rt/joint_states");
  EXPECT_EQ(DdsTopicName("plan/front_left_path"), "rt/plan/front_left_path");
}

TEST(Wire, LittleEndianCdrWithTheRos2Header) {
  // A JointState serializes as CDR_LE (00 01 00 00), then the header's stamp (int32 sec,
  // uint32 nanosec), the frame id (uint32 length with the NUL, bytes), the name sequence.
  sensor_msgs::msg::JointState js;
  js.header().stamp().sec(7);
  js.header().stamp().nanosec(5);
  js.header().frame_id("b");
  js.name({"a"});
  js.position({1.5});
  sensor_msgs::msg::JointStatePubSubType t;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(t.getSerializedSizeProvider(&js)());
  ASSERT_TRUE(t.serialize(&js, &payload));
  const std::vector<unsigned char> head(payload.data, payload.data + 18);
  const std::vector<unsigned char> want = {0x00, 0x01, 0x00, 0x00, 7, 0, 0, 0, 5, 0, 0, 0, 2, 0, 0, 0, 'b', 0};
  EXPECT_EQ(head, want);
  sensor_msgs::msg::JointState back;
  ASSERT_TRUE(t.deserialize(&payload, &back));
  EXPECT_EQ(back, js);
}

TEST(Convert, ReferenceTrajectoryRoundTrip) {
  // A gait reference on the default terrain through ReferenceTrajectory and back samples the
  // same (quaternions: 1e-12).
  const spot_kinematics::Model model = spot_kinematics::LoadDefaultModel();
  spot_control::JointTrajectory t;
  t.t = {0.0, 0.5, 1.25};
  for (int k = 0; k < 3; ++k) {
    spot_kinematics::Vector12d q = spot_kinematics::Vector12d::LinSpaced(0.1 * k, 1.0);
    t.q.push_back(q);
    t.v.push_back(-q);
    Eigen::Isometry3d b = Eigen::Isometry3d::Identity();
    b.translation() = Eigen::Vector3d(0.1 * k, 0.2, 0.45);
    b.linear() = Eigen::AngleAxisd(0.3 * k, Eigen::Vector3d(0.2, 0.1, 1).normalized()).toRotationMatrix();
    t.base.push_back(b);
    t.in_contact.push_back({true, k != 1, true, true});
    std::array<Eigen::Vector3d, 4> f;
    for (auto& x : f) x = Eigen::Vector3d(1, 2, 80 + k);
    t.contact_force.push_back(f);
  }
  t.footholds.push_back({spot_kinematics::Leg::kFrontRight, 1.0, Eigen::Vector3d(0.4, -0.1, 0), 1});
  t.final_feet = std::array<Eigen::Vector3d, 4>{Eigen::Vector3d(1, 1, 0), Eigen::Vector3d(1, -1, 0),
                                                Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, -1, 0)};
  const spot_control::JointTrajectory back = FromMsg(ToMsg(t, model));
  ASSERT_EQ(back.size(), 3u);
  for (double time : {0.0, 0.3, 0.9, 1.25}) {
    const auto a = t.sample(time), b = back.sample(time);
    EXPECT_EQ((a.q - b.q).norm(), 0.0);
    EXPECT_EQ((a.v - b.v).norm(), 0.0);
    ASSERT_TRUE(b.base && b.contact_force && b.in_contact);
    EXPECT_LT((a.base->matrix() - b.base->matrix()).norm(), 1e-12);
    EXPECT_EQ(*a.in_contact, *b.in_contact);
  }
  ASSERT_EQ(back.footholds.size(), 1u);
  EXPECT_EQ(back.footholds[0].leg, spot_kinematics::Leg::kFrontRight);
  ASSERT_TRUE(back.final_feet);
  EXPECT_EQ((*back.final_feet)[1], Eigen::Vector3d(1, -1, 0));
}

TEST(Convert, TerrainRoundTrip) {
  const terrain_io::Terrain t = terrain_io::DefaultTerrain();
  const terrain_io::Terrain back = FromMsg(ToMsg(t));
  ASSERT_EQ(back.stones.size(), t.stones.size());
  for (std::size_t i = 0; i < t.stones.size(); ++i) {
    EXPECT_EQ(back.stones[i].name(), t.stones[i].name());
    EXPECT_EQ(back.stones[i].vertices(), t.stones[i].vertices());
    EXPECT_EQ(back.stones[i].z(), t.stones[i].z());
  }
  EXPECT_EQ(back.start.left, t.start.left);
  EXPECT_EQ(back.goal, t.goal);
  EXPECT_TRUE(back.centerline.empty());
  // A course that turns keeps its centreline over the wire.
  const terrain_io::Terrain course = terrain_io::GenerateCourseTerrain({terrain_io::CourseShape::kL, 9});
  EXPECT_EQ(FromMsg(ToMsg(course)).centerline, course.centerline);
}

TEST(Convert, RobotRejectsBadCommands) {
  const spot_kinematics::Model model = spot_kinematics::LoadDefaultModel();
  spot_control::JointCommand c;
  c.q.setConstant(0.3);
  c.kp.setConstant(100);
  c.kd.setConstant(5);
  spot_gcs_msgs::msg::JointCommand m;
  ToMsg(c, 1.0, model, m);
  std::string why;
  ASSERT_TRUE(FromMsg(m, model, &why)) << why;
  EXPECT_EQ(FromMsg(m, model, &why)->q, c.q);
  auto expect_rejected = [&](spot_gcs_msgs::msg::JointCommand bad, const std::string& reason) {
    why.clear();
    EXPECT_FALSE(FromMsg(bad, model, &why));
    EXPECT_NE(why.find(reason), std::string::npos) << why;
  };
  auto nan = m;
  nan.position()[4] = std::numeric_limits<double>::quiet_NaN();
  expect_rejected(nan, "position[4] is not finite");
  auto inf = m;
  inf.effort()[0] = std::numeric_limits<double>::infinity();
  expect_rejected(inf, "effort[0] is not finite");
  auto short_kp = m;
  short_kp.k_q_p().pop_back();
  expect_rejected(short_kp, "k_q_p has 11 entries, expected 12");
  auto negative = m;
  negative.k_qd_p()[2] = -1;
  expect_rejected(negative, "negative");
  auto names = m;
  std::swap(names.name()[0], names.name()[1]);
  expect_rejected(names, "joint names");
}

TEST(Dds, TenThousandReliableCommandsUnderTenPercentLoss) {
  // Two participants in this process, delivery forced through the transport (no intraprocess
  // shortcut), UDP on 127.0.0.1 dropping 10 % of the writer's packets (Fast DDS's test
  // transport, per packet: DATA, HEARTBEAT and GAP alike), heartbeats every 50 ms. Every one of
  // 10^4 commands arrives, in order, none twice.
  using namespace eprosima::fastdds::dds;
  eprosima::fastrtps::LibrarySettingsAttributes lib;
  lib.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(lib);
  const int domain = spot_bridge_test::RandomDomain();
  ParticipantOptions wo;
  wo.domain = domain;
  wo.transport = Transport::kUdp;
  wo.drop_percent = 10;
  wo.heartbeat_period = 0.05;
  wo.name = "lossy_writer";
  ParticipantOptions ro = wo;
  ro.drop_percent = 0;
  ro.name = "reader";
  Participant pw(wo), pr(ro);
  const spot_kinematics::Model model = spot_kinematics::LoadDefaultModel();
  Reader<spot_gcs_msgs::msg::JointCommandPubSubType> reader(pr, "/joint_command", Qos::kKeepAll);
  Writer<spot_gcs_msgs::msg::JointCommandPubSubType> writer(pw, "/joint_command", Qos::kKeepAll);
  ASSERT_TRUE(writer.WaitMatched(1, std::chrono::seconds(20)));
  constexpr int kN = 10000;
  std::vector<int> got;
  got.reserve(kN);
  spot_gcs_msgs::msg::JointCommand in;
  spot_control::JointCommand c;
  spot_gcs_msgs::msg::JointCommand m;
  for (int i = 0; i < kN; ++i) {
    c.q.setConstant(i);
    ToMsg(c, i * 1e-3, model, m);
    while (!writer.write(m)) {  // KEEP_ALL: write blocks (then fails) while the history is full
      while (reader.take(in)) got.push_back(static_cast<int>(in.position()[0]));
    }
    while (reader.take(in)) got.push_back(static_cast<int>(in.position()[0]));
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (static_cast<int>(got.size()) < kN && std::chrono::steady_clock::now() < deadline) {
    if (reader.take(in, std::chrono::milliseconds(50))) got.push_back(static_cast<int>(in.position()[0]));
  }
  ASSERT_EQ(static_cast<int>(got.size()), kN);
  for (int i = 0; i < kN; ++i) ASSERT_EQ(got[static_cast<std::size_t>(i)], i) << "out of order or lost at " << i;
}
