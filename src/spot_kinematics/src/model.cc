#include "spot_kinematics/model.h"

#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include "spot_io/file.h"

namespace spot_kinematics {
namespace {

constexpr std::array<std::string_view, kNumLegs> kLegNames = {"front_left", "front_right",
                                                              "rear_left", "rear_right"};
constexpr std::array<std::string_view, 3> kJointSuffix = {"_hip_x", "_hip_y", "_knee"};
constexpr std::array<std::string_view, 3> kLinkSuffix = {"_hip", "_upper_leg", "_lower_leg"};

/// Collects console_bridge messages during parsing so they end up in the exception text
/// instead of on stderr. Not thread-safe (console_bridge's handler is global).
class CaptureHandler final : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char* /*filename*/,
           int /*line*/) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!messages.empty()) messages += "; ";
      messages += text;
    }
  }
  std::string messages;
};

Eigen::Vector3d ToEigen(const urdf::Vector3& v) { return {v.x, v.y, v.z}; }

Eigen::Isometry3d ToEigen(const urdf::Pose& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y,
                                  pose.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  t.translation() = ToEigen(pose.position);
  return t;
}

bool IsIdentityRotation(const urdf::Pose& pose) {
  const Eigen::Isometry3d t = ToEigen(pose);
  return (t.linear() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-12;
}

std::string fmt(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return s.str();
}

/// Reads mass, CoM and inertia of a link and checks them physically.
void ReadInertial(const urdf::Link& link, Body& body) {
  if (!link.inertial) throw UrdfError("link '" + link.name + "' has no <inertial>");
  const urdf::Inertial& in = *link.inertial;
  if (!std::isfinite(in.mass) || in.mass <= 0.0) {
    throw UrdfError("link '" + link.name + "': bad inertia: mass must be positive and finite, got " +
                    std::to_string(in.mass));
  }
  Eigen::Matrix3d inertia;
  inertia << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  if (!inertia.allFinite()) throw UrdfError("link '" + link.name + "': bad inertia: not finite");
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(inertia);
  const Eigen::Vector3d l = eig.eigenvalues();  // ascending
  const double tol = 1e-12 * std::max(1.0, l.cwiseAbs().maxCoeff());
  if (l(0) <= 0.0) {
    throw UrdfError("link '" + link.name +
                    "': bad inertia: not positive definite (eigenvalues " + fmt(l) + ")");
  }
  if (l(0) + l(1) < l(2) - tol) {
    throw UrdfError("link '" + link.name +
                    "': bad inertia: violates the triangle inequality (eigenvalues " + fmt(l) +
                    ")");
  }
  const Eigen::Isometry3d origin = ToEigen(in.origin);
  body.mass = in.mass;
  body.com = origin.translation();
  body.inertia = origin.linear() * inertia * origin.linear().transpose();
}

}  // namespace

std::string_view LegName(Leg leg) { return kLegNames[LegIndex(leg)]; }

Leg LegFromName(std::string_view name) {
  for (Leg leg : kAllLegs) {
    if (LegName(leg) == name) return leg;
  }
  throw std::invalid_argument("unknown leg name '" + std::string(name) +
                              "', expected front_left, front_right, rear_left or rear_right");
}

int Model::JointIndex(std::string_view joint_name) const {
  for (int i = 0; i < kNumJoints; ++i) {
    if (joint_names[i] == joint_name) return i;
  }
  return -1;
}

Model ParseModel(const std::string& urdf_xml) {
  CaptureHandler capture;
  console_bridge::useOutputHandler(&capture);
  urdf::ModelInterfaceSharedPtr urdf;
  try {
    urdf = urdf::parseURDF(urdf_xml);
  } catch (const std::exception& e) {
    console_bridge::restorePreviousOutputHandler();
    throw UrdfError(std::string("URDF parse error: ") + e.what());
  }
  console_bridge::restorePreviousOutputHandler();
  if (!urdf) {
    throw UrdfError("URDF parse error: " +
                    (capture.messages.empty() ? std::string("invalid XML") : capture.messages));
  }

  Model model;
  model.name = urdf->getName();
  auto root = urdf->getRoot();
  if (!root) throw UrdfError("URDF has no root link");

  std::set<std::string> used_links;
  Body base;
  base.name = root->name;
  ReadInertial(*root, base);
  model.bodies.push_back(base);
  used_links.insert(root->name);

  auto get_joint = [&](const std::string& name) {
    auto j = urdf->getJoint(name);
    if (!j) throw UrdfError("URDF is missing joint '" + name + "'");
    return j;
  };

  const std::array<Eigen::Vector3d, 3> expected_axis = {
      Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitY()};
  double foot_radius = -1.0;
  for (Leg leg : kAllLegs) {
    const std::string prefix(LegName(leg));
    LegGeometry& geom = model.legs[LegIndex(leg)];
    std::string parent_link = root->name;
    int parent_body = 0;
    for (int k = 0; k < 3; ++k) {
      const std::string jname = prefix + std::string(kJointSuffix[k]);
      const std::string lname = prefix + std::string(kLinkSuffix[k]);
      auto joint = get_joint(jname);
      if (joint->type != urdf::Joint::REVOLUTE) {
        throw UrdfError("joint '" + jname + "' must be revolute");
      }
      if (joint->parent_link_name != parent_link || joint->child_link_name != lname) {
        throw UrdfError("joint '" + jname + "' must connect '" + parent_link + "' -> '" + lname +
                        "', got '" + joint->parent_link_name + "' -> '" +
                        joint->child_link_name + "'");
      }
      if (!IsIdentityRotation(joint->parent_to_joint_origin_transform)) {
        throw UrdfError("joint '" + jname + "' origin must have rpy = 0 (closed-form IK)");
      }
      const Eigen::Vector3d axis = ToEigen(joint->axis);
      if ((axis - expected_axis[k]).norm() > 1e-12) {
        throw UrdfError("joint '" + jname + "' axis must be " + fmt(expected_axis[k]) + ", got " +
                        fmt(axis));
      }
      if (!joint->limits) throw UrdfError("joint '" + jname + "' has no <limit>");
      const auto& lim = *joint->limits;
      if (!std::isfinite(lim.lower) || !std::isfinite(lim.upper) || !(lim.lower < lim.upper) ||
          !(lim.effort > 0.0) || !(lim.velocity > 0.0)) {
        throw UrdfError("joint '" + jname +
                        "' needs finite limits with lower < upper and positive effort/velocity");
      }
      auto link = urdf->getLink(lname);
      if (!link) throw UrdfError("URDF is missing link '" + lname + "'");
      Body body;
      body.name = lname;
      body.parent = parent_body;
      body.joint_name = jname;
      body.placement = ToEigen(joint->parent_to_joint_origin_transform);
      body.axis = axis;
      body.q_index = 3 * LegIndex(leg) + k;
      ReadInertial(*link, body);
      model.bodies.push_back(body);
      used_links.insert(lname);
      const int idx = static_cast<int>(model.bodies.size()) - 1;
      geom.bodies[k] = idx;
      model.joint_names[body.q_index] = jname;
      model.joint_body[body.q_index] = idx;
      model.q_lower(body.q_index) = lim.lower;
      model.q_upper(body.q_index) = lim.upper;
      model.effort_limit(body.q_index) = lim.effort;
      model.velocity_limit(body.q_index) = lim.velocity;
      const Eigen::Vector3d o = body.placement.translation();
      (k == 0 ? geom.hip_x_origin : k == 1 ? geom.hip_y_origin : geom.knee_origin) = o;
      parent_link = lname;
      parent_body = idx;
    }
    // Foot: fixed joint from the lower leg to a massless foot link with a sphere collision.
    const std::string fj = prefix + "_foot_joint";
    const std::string fl = prefix + "_foot";
    auto foot_joint = get_joint(fj);
    if (foot_joint->type != urdf::Joint::FIXED || foot_joint->parent_link_name != parent_link ||
        foot_joint->child_link_name != fl) {
      throw UrdfError("joint '" + fj + "' must be a fixed joint '" + parent_link + "' -> '" + fl +
                      "'");
    }
    if (!IsIdentityRotation(foot_joint->parent_to_joint_origin_transform)) {
      throw UrdfError("joint '" + fj + "' origin must have rpy = 0");
    }
    geom.foot_offset = ToEigen(foot_joint->parent_to_joint_origin_transform.position);
    geom.l1 = geom.hip_y_origin.y() + geom.knee_origin.y() + geom.foot_offset.y();
    geom.l2 = std::hypot(geom.knee_origin.x(), geom.knee_origin.z());
    geom.l3 = std::hypot(geom.foot_offset.x(), geom.foot_offset.z());
    if (!(geom.l2 > 0.0) || !(geom.l3 > 0.0)) {
      throw UrdfError("leg '" + prefix + "': knee origin and foot offset need sagittal length");
    }
    geom.knee_angle_offset = std::atan2(geom.knee_origin.x(), geom.knee_origin.z()) -
                             std::atan2(geom.foot_offset.x(), geom.foot_offset.z());
    auto foot = urdf->getLink(fl);
    if (!foot) throw UrdfError("URDF is missing link '" + fl + "'");
    if (foot->inertial && foot->inertial->mass != 0.0) {
      throw UrdfError("link '" + fl + "' must be massless (merge its mass into the lower leg)");
    }
    double r = -1.0;
    for (const auto& c : foot->collision_array) {
      if (c && c->geometry && c->geometry->type == urdf::Geometry::SPHERE &&
          ToEigen(c->origin.position).norm() < 1e-12) {
        r = std::static_pointer_cast<urdf::Sphere>(c->geometry)->radius;
      }
    }
    if (!(r > 0.0)) {
      throw UrdfError("link '" + fl + "' needs a <collision> sphere centred at its origin");
    }
    if (foot_radius > 0.0 && std::abs(foot_radius - r) > 1e-12) {
      throw UrdfError("all foot spheres must have the same radius");
    }
    foot_radius = r;
    used_links.insert(fl);
  }
  // Any other link must be massless: otherwise the CoM and momenta would silently be wrong.
  std::vector<urdf::LinkSharedPtr> links;
  urdf->getLinks(links);
  for (const auto& l : links) {
    if (used_links.count(l->name) == 0 && l->inertial && l->inertial->mass != 0.0) {
      throw UrdfError("link '" + l->name + "' has mass but is not part of the Spot leg model");
    }
  }
  model.foot_radius = foot_radius;
  model.total_mass = 0.0;
  for (const Body& b : model.bodies) model.total_mass += b.mass;
  return model;
}

namespace {
constexpr std::size_t kMaxUrdfBytes = std::size_t{16} << 20;  // spot.urdf is 20 kB
}  // namespace

Model LoadModel(const std::string& path) {
  std::string text;
  try {
    text = spot_io::ReadFile(path, "URDF file", kMaxUrdfBytes);
  } catch (const spot_io::IoError& e) {
    throw UrdfError(e.what());
  }
  try {
    return ParseModel(text);
  } catch (const UrdfError& e) {
    throw UrdfError(path + ": " + e.what());
  }
}

std::string DefaultUrdfPath() {
  const std::string installed = SPOT_KINEMATICS_INSTALL_URDF;
  if (std::ifstream(installed).good()) return installed;
  return SPOT_KINEMATICS_SOURCE_URDF;
}

Model LoadDefaultModel() { return LoadModel(DefaultUrdfPath()); }

}  // namespace spot_kinematics
