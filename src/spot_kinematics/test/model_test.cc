#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "spot_kinematics/model.h"
#include "test_util.h"

namespace spot_kinematics {
namespace {

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string UrdfText() { return ReadFile(DefaultUrdfPath()); }

/// Replaces the first occurrence of `from` (which must exist) in the URDF text.
std::string mutated(const std::string& from, const std::string& to) {
  std::string s = UrdfText();
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) s.replace(pos, from.size(), to);
  return s;
}

void ExpectUrdfError(const std::string& xml, const std::string& pattern) {
  try {
    (void)ParseModel(xml);
    ADD_FAILURE() << "expected UrdfError matching " << pattern;
  } catch (const UrdfError& e) {
    EXPECT_TRUE(std::regex_search(e.what(), std::regex(pattern)))
        << "message: " << e.what() << "\npattern: " << pattern;
  }
}

TEST(Model, LoadsSpotFromUrdf) {
  const Model& m = test::SpotModel();
  EXPECT_EQ(m.bodies.size(), 13u);
  EXPECT_EQ(m.name, "spot");
  // 32.86 + 4 * (1.68 + 2.34 + 0.35) = 50.34 kg (SPOT_NOTES sec. 1, spot_macro set).
  EXPECT_NEAR(m.total_mass, 50.34, 1e-12);
  EXPECT_NEAR(m.foot_radius, 0.036, 1e-15);
  EXPECT_EQ(m.joint_names[0], "front_left_hip_x");
  EXPECT_EQ(m.joint_names[5], "front_right_knee");
  EXPECT_EQ(m.joint_names[11], "rear_right_knee");
  EXPECT_EQ(m.JointIndex("rear_left_hip_y"), 7);
  EXPECT_EQ(m.JointIndex("nope"), -1);
  EXPECT_NEAR(m.leg(Leg::kRearRight).hip_x_origin.x(), -0.29785, 1e-15);
  EXPECT_NEAR(m.leg(Leg::kRearRight).hip_y_origin.y(), -0.110945, 1e-15);
  EXPECT_NEAR(m.leg(Leg::kFrontLeft).knee_origin.x(), 0.025, 1e-15);
  EXPECT_NEAR(m.leg(Leg::kFrontLeft).foot_offset.z(), -0.3365, 1e-15);
  EXPECT_NEAR(m.q_upper(m.JointIndex("rear_left_knee")), -0.267153, 1e-15);
  EXPECT_NEAR(m.effort_limit(2), 115.0, 1e-15);
  EXPECT_NEAR(m.velocity_limit(0), 17.647, 1e-15);
  // The IK constants derived at load (SPOT_NOTES sec. 6).
  for (Leg leg : kAllLegs) {
    const LegGeometry& g = m.leg(leg);
    EXPECT_NEAR(std::abs(g.l1), 0.110945, 1e-15);
    EXPECT_EQ(g.l1 > 0.0, IsLeftLeg(leg));
    EXPECT_NEAR(g.l2, std::hypot(0.025, 0.3205), 1e-15);
    EXPECT_NEAR(g.l3, 0.3365, 1e-15);
    EXPECT_NEAR(g.knee_angle_offset, -std::atan2(0.025, 0.3205), 1e-15);
    EXPECT_NEAR(g.knee_angle_offset, -0.0779, 1e-4);
  }
}

TEST(Model, LegNames) {
  for (Leg leg : kAllLegs) EXPECT_EQ(LegFromName(LegName(leg)), leg);
  EXPECT_THROW((void)LegFromName("middle_left"), std::invalid_argument);
}

TEST(Model, MalformedXml) {
  ExpectUrdfError("<robot name='x'><link name='a'>", "URDF parse error");
  ExpectUrdfError("not xml at all", "URDF parse error");
}

TEST(Model, MissingFile) {
  EXPECT_THROW((void)LoadModel("/nonexistent/spot.urdf"), UrdfError);
}

TEST(Model, MissingJoint) {
  ExpectUrdfError(mutated("name=\"rear_left_knee\"", "name=\"rear_left_kne\""),
                  "missing joint 'rear_left_knee'");
}

TEST(Model, BadInertia) {
  // Negative mass.
  ExpectUrdfError(mutated("<mass value=\"2.34\"/>", "<mass value=\"-2.34\"/>"),
                  "front_left_upper_leg.*bad inertia.*mass");
  // Triangle inequality: izz > ixx + iyy.
  ExpectUrdfError(mutated("izz=\"0.002265435737304666\"", "izz=\"0.01\""),
                  "front_left_hip.*bad inertia.*triangle");
  // Not positive definite.
  ExpectUrdfError(mutated("ixx=\"0.236866\"", "ixx=\"-0.1\""),
                  "body.*bad inertia.*positive definite");
}

TEST(Model, DegenerateLegLength) {
  // A knee origin on the hip_y axis leaves the IK without an upper-leg length.
  ExpectUrdfError(mutated("<origin xyz=\"0.025 0 -0.3205\"", "<origin xyz=\"0 0 0\""),
                  "front_left.*sagittal length");
}

TEST(Model, WrongAxisAndMissingFoot) {
  const std::string hy = "<joint name=\"front_left_hip_y\" type=\"revolute\">\n"
                         "    <origin xyz=\"0 0.110945 0\" rpy=\"0 0 0\"/>\n"
                         "    <axis xyz=\"0 1 0\"/>";
  std::string bad = hy;
  bad.replace(bad.find("0 1 0"), 5, "1 0 0");
  ExpectUrdfError(mutated(hy, bad), "front_left_hip_y' axis");
  ExpectUrdfError(mutated("<sphere radius=\"0.036\"/>", "<box size=\"0.1 0.1 0.1\"/>"),
                  "front_left_foot' needs a <collision> sphere");
}

}  // namespace
}  // namespace spot_kinematics
