#include "spot_kinematics/kinematics.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace spot_kinematics {
namespace {

void CheckSize(const char* what, Eigen::Index got, Eigen::Index expected) {
  if (got != expected) {
    throw std::invalid_argument(std::string(what) + " has the wrong size: expected " +
                                std::to_string(expected) + ", got " + std::to_string(got));
  }
}

inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

/// Rotation by `angle` about the unit axis `a`; the coordinate axes (all of Spot's joints) skip
/// the general Rodrigues formula.
inline Eigen::Matrix3d AxisRotation(const Eigen::Vector3d& a, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Eigen::Matrix3d r;
  if (a.y() == 0.0 && a.z() == 0.0 && a.x() == 1.0) {
    r << 1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c;
  } else if (a.x() == 0.0 && a.z() == 0.0 && a.y() == 1.0) {
    r << c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c;
  } else {
    r = Eigen::AngleAxisd(angle, a).toRotationMatrix();
  }
  return r;
}

}  // namespace

Data::Data(const Model& model)
    : body_pose(model.bodies.size(), Eigen::Isometry3d::Identity()),
      axis_world(model.bodies.size(), Eigen::Vector3d::Zero()),
      com_world(model.bodies.size(), Eigen::Vector3d::Zero()) {
  for (auto& p : foot_position) p.setZero();
  for (auto& j : foot_jacobian) j.setZero();
}

void ForwardKinematics(const Model& model, Data& data, const Eigen::Isometry3d& base,
                       const Eigen::Ref<const Eigen::VectorXd>& q) {
  CheckSize("q", q.size(), model.nq());
  CheckSize("data.body_pose", static_cast<Eigen::Index>(data.body_pose.size()),
            static_cast<Eigen::Index>(model.bodies.size()));
  const std::size_t n = model.bodies.size();
  data.body_pose[0] = base;
  data.axis_world[0].setZero();
  data.com_world[0] = base * model.bodies[0].com;
  for (std::size_t i = 1; i < n; ++i) {
    const Body& b = model.bodies[i];
    const Eigen::Isometry3d& parent = data.body_pose[static_cast<std::size_t>(b.parent)];
    Eigen::Isometry3d& pose = data.body_pose[i];
    pose.translation() = parent * b.placement.translation();
    const Eigen::Matrix3d joint_frame = parent.linear() * b.placement.linear();
    pose.linear() = joint_frame * AxisRotation(b.axis, q(b.q_index));
    data.axis_world[i] = joint_frame * b.axis;
    data.com_world[i] = pose * b.com;
  }
  for (Leg leg : kAllLegs) {
    const LegGeometry& g = model.leg(leg);
    data.foot_position[LegIndex(leg)] =
        data.body_pose[static_cast<std::size_t>(g.bodies[2])] * g.foot_offset;
  }
}

const std::array<Eigen::Vector3d, kNumLegs>& FootPositions(
    const Model& model, Data& data, const Eigen::Isometry3d& base,
    const Eigen::Ref<const Eigen::VectorXd>& q) {
  ForwardKinematics(model, data, base, q);
  return data.foot_position;
}

const std::array<Matrix3x18d, kNumLegs>& ComputeFootJacobians(const Model& model, Data& data) {
  const Eigen::Vector3d& pb = data.body_pose[0].translation();
  for (Leg leg : kAllLegs) {
    const int l = LegIndex(leg);
    Matrix3x18d& J = data.foot_jacobian[l];
    J.setZero();
    const Eigen::Vector3d& p = data.foot_position[l];
    J.block<3, 3>(0, 0).setIdentity();
    J.block<3, 3>(0, 3) = -skew(p - pb);
    for (int k = 0; k < 3; ++k) {
      const auto bi = static_cast<std::size_t>(model.leg(leg).bodies[k]);
      J.col(6 + model.bodies[bi].q_index) =
          data.axis_world[bi].cross(p - data.body_pose[bi].translation());
    }
  }
  return data.foot_jacobian;
}

const Eigen::Vector3d& CenterOfMass(const Model& model, Data& data) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < model.bodies.size(); ++i) {
    sum += model.bodies[i].mass * data.com_world[i];
  }
  data.com = sum / model.total_mass;
  return data.com;
}

const Eigen::Vector3d& CenterOfMass(const Model& model, Data& data, const Eigen::Isometry3d& base,
                                    const Eigen::Ref<const Eigen::VectorXd>& q) {
  ForwardKinematics(model, data, base, q);
  return CenterOfMass(model, data);
}

const Matrix3x18d& ComputeComJacobian(const Model& model, Data& data) {
  CenterOfMass(model, data);
  Matrix3x18d& J = data.com_jacobian;
  J.setZero();
  J.block<3, 3>(0, 0).setIdentity();
  J.block<3, 3>(0, 3) = -skew(data.com - data.body_pose[0].translation());
  // Joint columns: a_j x sum_{i in subtree(j)} m_i (c_i - o_j) / M, accumulated by walking up
  // from every body to its ancestors.
  const double inv_m = 1.0 / model.total_mass;
  for (std::size_t i = 1; i < model.bodies.size(); ++i) {
    const Eigen::Vector3d mc = model.bodies[i].mass * inv_m * data.com_world[i];
    const double mi = model.bodies[i].mass * inv_m;
    for (int j = static_cast<int>(i); j > 0; j = model.bodies[static_cast<std::size_t>(j)].parent) {
      const auto ju = static_cast<std::size_t>(j);
      J.col(6 + model.bodies[ju].q_index) +=
          data.axis_world[ju].cross(mc - mi * data.body_pose[ju].translation());
    }
  }
  return J;
}

const Matrix6x18d& ComputeCentroidalMap(const Model& model, Data& data) {
  CenterOfMass(model, data);
  const double m = model.total_mass;
  const Eigen::Vector3d& c = data.com;
  Matrix6x18d& A = data.centroidal_map;
  A.setZero();
  // Base linear velocity: translates every body.
  A.block<3, 3>(0, 0) = m * Eigen::Matrix3d::Identity();
  // Base angular velocity about the base origin: linear part -M [c - p_b]x; angular part the
  // locked (composite) inertia about the CoM, sum_i I_i^w - m_i [c_i - c]x^2.
  A.block<3, 3>(0, 3) = -m * skew(c - data.body_pose[0].translation());
  Eigen::Matrix3d locked = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < model.bodies.size(); ++i) {
    const Body& b = model.bodies[i];
    const Eigen::Matrix3d& R = data.body_pose[i].linear();
    const Eigen::Matrix3d Iw = R * b.inertia * R.transpose();
    const Eigen::Vector3d r = data.com_world[i] - c;
    const Eigen::Matrix3d rx = skew(r);
    locked += Iw - b.mass * rx * rx;
    // Joint columns: every ancestor joint j of body i moves it with c_i dot = a_j x (c_i - o_j),
    // omega_i = a_j: linear m_i c_i dot, angular m_i (c_i - c) x c_i dot + I_i^w a_j.
    for (int j = static_cast<int>(i); j > 0; j = model.bodies[static_cast<std::size_t>(j)].parent) {
      const auto ju = static_cast<std::size_t>(j);
      const Eigen::Vector3d& a = data.axis_world[ju];
      const Eigen::Vector3d vel = a.cross(data.com_world[i] - data.body_pose[ju].translation());
      auto col = A.col(6 + model.bodies[ju].q_index);
      col.head<3>() += b.mass * vel;
      col.tail<3>() += b.mass * r.cross(vel) + Iw * a;
    }
  }
  A.block<3, 3>(3, 3) = locked;
  return A;
}

const Eigen::Matrix<double, 6, 1>& ComputeCentroidalMomentum(
    const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& v) {
  CheckSize("v", v.size(), model.nv());
  ComputeCentroidalMap(model, data);
  data.centroidal_momentum = data.centroidal_map * v;
  return data.centroidal_momentum;
}

void ComputeKinematics(const Model& model, Data& data, const Eigen::Isometry3d& base,
                       const Eigen::Ref<const Eigen::VectorXd>& q) {
  ForwardKinematics(model, data, base, q);
  ComputeFootJacobians(model, data);
  ComputeComJacobian(model, data);
}

Eigen::Isometry3d IntegrateBase(const Eigen::Isometry3d& base,
                                const Eigen::Ref<const Eigen::VectorXd>& v, double dt) {
  CheckSize("v", v.size(), kNv);
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.translation() = base.translation() + dt * v.head<3>();
  const Eigen::Vector3d w = dt * v.segment<3>(3);
  const double angle = w.norm();
  const Eigen::Matrix3d dR = angle > 0.0
                                 ? Eigen::AngleAxisd(angle, w / angle).toRotationMatrix()
                                 : Eigen::Matrix3d::Identity();
  out.linear() = dR * base.linear();
  return out;
}

}  // namespace spot_kinematics
