// The btMultiBody builder against the URDF: counts, joint order, masses, inertias, and Bullet's
// own link frames / CoMs / world inertias against spot_kinematics' independent URDF loader.
#include <algorithm>
#include <fstream>
#include <random>
#include <sstream>

#include <gtest/gtest.h>
#include <spot_kinematics/data.h>
#include <spot_kinematics/kinematics.h>

#include "multibody_builder.h"
#include "spot_sim/simulator.h"
#include "test_util.h"

namespace spot_sim {
namespace {

using spot_kinematics::Model;

using test::model;

std::string ReadUrdf() {
  std::ifstream in(spot_kinematics::DefaultUrdfPath());
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> JointOrder() {
  return {model().joint_names.begin(), model().joint_names.end()};
}

TEST(Builder, CountsAndJointOrderMatchTheUrdf) {
  const RobotInfo info = internal::DescribeUrdf(ReadUrdf(), JointOrder());
  EXPECT_EQ(info.urdf_links, 17);  // body + 4 x (hip, upper leg, lower leg, foot)
  EXPECT_EQ(info.urdf_revolute_joints, 12);
  EXPECT_EQ(info.urdf_fixed_joints, 4);
  ASSERT_EQ(info.links.size(), 12u);
  EXPECT_EQ(info.base.name, "body");
  for (int i = 0; i < 12; ++i) {
    const BuiltLink& l = info.links[static_cast<std::size_t>(i)];
    EXPECT_EQ(l.joint, model().joint_names[static_cast<std::size_t>(i)]);
    EXPECT_EQ(l.index, i);
    EXPECT_EQ(l.parent, i % 3 == 0 ? -1 : i - 1) << l.joint;
    EXPECT_NEAR(l.lower, model().q_lower(i), 1e-15);
    EXPECT_NEAR(l.upper, model().q_upper(i), 1e-15);
    EXPECT_NEAR(l.effort, model().effort_limit(i), 1e-15);
    // Lower legs carry the merged foot link and its sphere.
    if (i % 3 == 2) {
      ASSERT_EQ(l.merged_links.size(), 1u);
      EXPECT_NE(l.merged_links[0].find("_foot"), std::string::npos);
      bool sphere = false;
      for (const auto& c : l.collisions) {
        if (c.type == CollisionPrimitive::Type::kSphere) {
          sphere = true;
          EXPECT_NEAR(c.size.x(), model().foot_radius, 1e-15);
          EXPECT_NEAR((c.origin.translation() - Eigen::Vector3d(0, 0, -0.3365)).norm(), 0.0, 1e-15);
        }
      }
      EXPECT_TRUE(sphere) << l.name;
    }
  }
  EXPECT_NEAR(info.total_mass, 50.34, 1e-9);
  EXPECT_NEAR(info.total_mass, model().total_mass, 1e-12);
}

TEST(Builder, MassesAndInertiasAreTheFileValuesNotRecomputed) {
  const RobotInfo info = internal::DescribeUrdf(ReadUrdf(), JointOrder());
  const Model& m = model();
  auto check = [&](const BuiltLink& l) {
    int b = -1;
    for (std::size_t k = 0; k < m.bodies.size(); ++k) {
      if (m.bodies[k].name == l.name) b = static_cast<int>(k);
    }
    ASSERT_GE(b, 0) << l.name;
    const auto& body = m.bodies[static_cast<std::size_t>(b)];
    EXPECT_NEAR(l.mass, body.mass, 1e-12) << l.name;
    EXPECT_LT((l.com - body.com).norm(), 1e-12) << l.name;
    EXPECT_LT((l.inertia - body.inertia).norm(), 1e-12) << l.name;
    // The diagonalisation Bullet gets reproduces the inertia.
    const Eigen::Matrix3d back =
        l.principal_axes * l.principal_inertia.asDiagonal() * l.principal_axes.transpose();
    EXPECT_LT((back - l.inertia).norm(), 1e-12) << l.name;
    EXPECT_NEAR(l.principal_axes.determinant(), 1.0, 1e-12);
  };
  check(info.base);
  for (const auto& l : info.links) check(l);
  // The body is a solid box of its 0.84 x 0.24 x 0.17 m collision box and 32.86 kg (issue 11):
  // Ixx = m (0.24^2 + 0.17^2) / 12 = 0.2369, Iyy = 2.011, Izz = 2.090 (the URDF's, rounded to
  // 1e-6), and Bullet gets exactly the file's values (principal inertia, ascending).
  const double mb = 32.86;
  Eigen::Vector3d box(mb * (0.24 * 0.24 + 0.17 * 0.17) / 12, mb * (0.84 * 0.84 + 0.17 * 0.17) / 12,
                      mb * (0.84 * 0.84 + 0.24 * 0.24) / 12);
  Eigen::Vector3d got = info.base.principal_inertia;
  std::sort(got.data(), got.data() + 3);
  EXPECT_LT((got - box).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(Builder, BulletStateMatchesSpotKinematicsForwardKinematics) {
  Simulator sim({test::square("ground", -2, 2, -2, 2)});
  const Model& m = sim.model();
  spot_kinematics::Data data(m);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    Vector12d q;
    for (int i = 0; i < 12; ++i) q(i) = m.q_lower(i) + u(rng) * (m.q_upper(i) - m.q_lower(i));
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.linear() = Eigen::Quaterniond(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5)
                        .normalized()
                        .toRotationMatrix();
    base.translation() = Eigen::Vector3d(u(rng), u(rng), 1.0 + u(rng));
    sim.reset(base, q);
    EXPECT_LT((sim.ground_truth().q - q).norm(), 1e-12);
    EXPECT_LT((sim.ground_truth().base.matrix() - base.matrix()).norm(), 1e-12);
    spot_kinematics::ForwardKinematics(m, data, base, q);
    double total = sim.BulletLinkMass(-1);
    for (int link = -1; link < 12; ++link) {
      const int b = link < 0 ? 0 : m.joint_body[static_cast<std::size_t>(link)];
      const auto& body = m.bodies[static_cast<std::size_t>(b)];
      EXPECT_LT((sim.BulletLinkPose(link).matrix() - data.body_pose[static_cast<std::size_t>(b)].matrix()).norm(), 1e-12)
          << body.name;
      EXPECT_LT((sim.BulletLinkCom(link) - data.com_world[static_cast<std::size_t>(b)]).norm(), 1e-12) << body.name;
      const Eigen::Matrix3d R = data.body_pose[static_cast<std::size_t>(b)].linear();
      EXPECT_LT((sim.BulletLinkInertiaWorld(link) - R * body.inertia * R.transpose()).norm(), 1e-12)
          << body.name;
      EXPECT_NEAR(sim.BulletLinkMass(link), body.mass, 1e-12);
      if (link >= 0) total += sim.BulletLinkMass(link);
    }
    EXPECT_NEAR(total, m.total_mass, 1e-12);
    for (int l = 0; l < 4; ++l) {
      EXPECT_LT((sim.ground_truth().foot_position[static_cast<std::size_t>(l)] -
                 data.foot_position[static_cast<std::size_t>(l)]).norm(), 1e-12);
    }
  }
}

TEST(Builder, RejectsUnusableUrdfs) {
  const std::string urdf = ReadUrdf();
  EXPECT_THROW((void)internal::DescribeUrdf("<robot", JointOrder()), std::runtime_error);
  auto order = JointOrder();
  order.pop_back();
  EXPECT_THROW((void)internal::DescribeUrdf(urdf, order), std::runtime_error);
  order = JointOrder();
  std::swap(order[0], order[1]);  // hip_y before its parent hip_x
  EXPECT_THROW((void)internal::DescribeUrdf(urdf, order), std::runtime_error);
  std::string bad = urdf;
  const auto pos = bad.find("<sphere radius=\"0.036\"/>");
  bad.replace(pos, std::string("<sphere radius=\"0.036\"/>").size(), "<mesh filename=\"foot.stl\"/>");
  EXPECT_THROW((void)internal::DescribeUrdf(bad, JointOrder()), std::runtime_error);
}

}  // namespace
}  // namespace spot_sim
