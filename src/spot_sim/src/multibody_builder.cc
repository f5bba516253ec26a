#include "multibody_builder.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <urdf_parser/urdf_parser.h>

namespace spot_sim::internal {
namespace {

Eigen::Isometry3d ToEigen(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return t;
}

/// Mass, CoM and inertia about the CoM in the link frame; zero mass if the link has none.
void LinkInertial(const urdf::Link& link, double& mass, Eigen::Vector3d& com, Eigen::Matrix3d& I) {
  mass = 0.0;
  com.setZero();
  I.setZero();
  if (!link.inertial) return;
  const urdf::Inertial& in = *link.inertial;
  if (!(in.mass > 0.0) || !std::isfinite(in.mass)) {
    throw std::runtime_error("URDF link '" + link.name + "': mass must be positive and finite");
  }
  Eigen::Matrix3d Ii;
  Ii << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  const Eigen::Isometry3d o = ToEigen(in.origin);
  mass = in.mass;
  com = o.translation();
  I = o.linear() * Ii * o.linear().transpose();
}

/// Adds body (m2, c2, I2) to (m, c, I) (same frame, inertias about their own CoMs).
void MergeInertia(double& m, Eigen::Vector3d& c, Eigen::Matrix3d& I, double m2,
                  const Eigen::Vector3d& c2, const Eigen::Matrix3d& I2) {
  if (m2 <= 0.0) return;
  const double mt = m + m2;
  const Eigen::Vector3d ct = (m * c + m2 * c2) / mt;
  auto shift = [](double mass, const Eigen::Vector3d& d) {
    return (mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose())).eval();
  };
  I = I + shift(m, c - ct) + I2 + shift(m2, c2 - ct);
  m = mt;
  c = ct;
}

void AddCollisions(const urdf::Link& link, const Eigen::Isometry3d& link_in_owner,
                   std::vector<CollisionPrimitive>& out) {
  for (const auto& col : link.collision_array) {
    if (!col || !col->geometry) continue;
    CollisionPrimitive p;
    p.from_link = link.name;
    p.origin = link_in_owner * ToEigen(col->origin);
    switch (col->geometry->type) {
      case urdf::Geometry::BOX: {
        const auto b = std::dynamic_pointer_cast<urdf::Box>(col->geometry);
        p.type = CollisionPrimitive::Type::kBox;
        p.size = Eigen::Vector3d(b->dim.x, b->dim.y, b->dim.z);
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto c = std::dynamic_pointer_cast<urdf::Cylinder>(col->geometry);
        p.type = CollisionPrimitive::Type::kCylinder;
        p.size = Eigen::Vector3d(c->radius, c->radius, c->length);
        break;
      }
      case urdf::Geometry::SPHERE: {
        const auto s = std::dynamic_pointer_cast<urdf::Sphere>(col->geometry);
        p.type = CollisionPrimitive::Type::kSphere;
        p.size = Eigen::Vector3d::Constant(s->radius);
        break;
      }
      default:
        throw std::runtime_error("URDF link '" + link.name +
                                 "': only box, cylinder and sphere collisions are supported");
    }
    if (!(p.size.minCoeff() > 0.0) || !p.size.allFinite()) {
      throw std::runtime_error("URDF link '" + link.name + "': collision size must be positive");
    }
    out.push_back(p);
  }
}

/// Fills mass/inertia/collisions of `owner` from `link` and, recursively, its fixed children.
/// Records every URDF link's (owner body, pose in owner) in `where`.
void CollectBody(const urdf::Link& link, const Eigen::Isometry3d& link_in_owner, BuiltLink& owner,
                 std::map<std::string, std::pair<int, Eigen::Isometry3d>>& where, int owner_index) {
  double m;
  Eigen::Vector3d c;
  Eigen::Matrix3d I;
  LinkInertial(link, m, c, I);
  const Eigen::Vector3d c_owner = link_in_owner * c;
  const Eigen::Matrix3d I_owner = link_in_owner.linear() * I * link_in_owner.linear().transpose();
  MergeInertia(owner.mass, owner.com, owner.inertia, m, c_owner, I_owner);
  AddCollisions(link, link_in_owner, owner.collisions);
  where[link.name] = {owner_index, link_in_owner};
  for (const auto& j : link.child_joints) {
    if (j->type != urdf::Joint::FIXED) continue;
    urdf::LinkConstSharedPtr cl;
    for (const auto& l : link.child_links) {
      if (l->name == j->child_link_name) cl = l;
    }
    if (!cl) throw std::runtime_error("URDF joint '" + j->name + "': child link not found");
    owner.merged_links.push_back(cl->name);
    CollectBody(*cl, link_in_owner * ToEigen(j->parent_to_joint_origin_transform), owner, where,
                owner_index);
  }
}

void FinishInertia(BuiltLink& b) {
  if (!(b.mass > 0.0)) {
    throw std::runtime_error("URDF link '" + b.name + "': a moving body needs a positive mass");
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(b.inertia);
  if (es.info() != Eigen::Success || es.eigenvalues().minCoeff() <= 0.0) {
    throw std::runtime_error("URDF link '" + b.name + "': inertia is not positive definite");
  }
  b.principal_inertia = es.eigenvalues();
  b.principal_axes = es.eigenvectors();
  if (b.principal_axes.determinant() < 0.0) b.principal_axes.col(2) *= -1.0;
}

btCollisionShape* MakeShape(const CollisionPrimitive& p,
                            std::vector<std::unique_ptr<btCollisionShape>>& shapes) {
  btCollisionShape* s = nullptr;
  switch (p.type) {
    case CollisionPrimitive::Type::kBox:
      s = new btBoxShape(ToBt(Eigen::Vector3d(p.size / 2.0)));
      break;
    case CollisionPrimitive::Type::kCylinder:
      s = new btCylinderShapeZ(btVector3(p.size.x(), p.size.y(), p.size.z() / 2.0));
      break;
    case CollisionPrimitive::Type::kSphere:
      s = new btSphereShape(p.size.x());
      break;
  }
  shapes.emplace_back(s);
  return s;
}

}  // namespace

btTransform ToBt(const Eigen::Isometry3d& t) {
  const Eigen::Quaterniond q(t.linear());
  return btTransform(btQuaternion(q.x(), q.y(), q.z(), q.w()), ToBt(Eigen::Vector3d(t.translation())));
}

Eigen::Isometry3d FromBt(const btTransform& t) {
  const btQuaternion q = t.getRotation();
  Eigen::Isometry3d e = Eigen::Isometry3d::Identity();
  e.linear() = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized().toRotationMatrix();
  e.translation() = FromBt(t.getOrigin());
  return e;
}

RobotInfo DescribeUrdf(const std::string& urdf_xml, const std::vector<std::string>& joint_order) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf_xml);
  if (!model) throw std::runtime_error("URDF could not be parsed");
  const auto root = model->getRoot();
  if (!root) throw std::runtime_error("URDF has no root link");
  RobotInfo info;
  info.urdf_links = static_cast<int>(model->links_.size());
  for (const auto& [name, j] : model->joints_) {
    if (j->type == urdf::Joint::REVOLUTE) {
      ++info.urdf_revolute_joints;
    } else if (j->type == urdf::Joint::FIXED) {
      ++info.urdf_fixed_joints;
    } else {
      throw std::runtime_error("URDF joint '" + name + "': only revolute and fixed joints are supported");
    }
  }
  if (static_cast<int>(joint_order.size()) != info.urdf_revolute_joints) {
    throw std::runtime_error("joint order lists " + std::to_string(joint_order.size()) +
                             " joints, the URDF has " +
                             std::to_string(info.urdf_revolute_joints) + " revolute joints");
  }
  // URDF link name -> (Bullet body index, pose of the link in that body's URDF frame).
  std::map<std::string, std::pair<int, Eigen::Isometry3d>> where;
  info.base.name = root->name;
  info.base.index = -1;
  CollectBody(*root, Eigen::Isometry3d::Identity(), info.base, where, -1);
  FinishInertia(info.base);
  for (std::size_t i = 0; i < joint_order.size(); ++i) {
    const auto j = model->getJoint(joint_order[i]);
    if (!j) throw std::runtime_error("URDF has no joint '" + joint_order[i] + "'");
    if (j->type != urdf::Joint::REVOLUTE) {
      throw std::runtime_error("URDF joint '" + j->name + "' is not revolute");
    }
    const auto parent_it = where.find(j->parent_link_name);
    if (parent_it == where.end()) {
      throw std::runtime_error("URDF joint '" + j->name + "': its parent link '" +
                               j->parent_link_name + "' is not built before it (joint order)");
    }
    if (!j->limits) throw std::runtime_error("URDF joint '" + j->name + "' has no <limit>");
    BuiltLink b;
    b.name = j->child_link_name;
    b.joint = j->name;
    b.index = static_cast<int>(i);
    b.parent = parent_it->second.first;
    b.joint_origin = parent_it->second.second * ToEigen(j->parent_to_joint_origin_transform);
    b.axis = Eigen::Vector3d(j->axis.x, j->axis.y, j->axis.z);
    if (!(b.axis.norm() > 0.0)) throw std::runtime_error("URDF joint '" + j->name + "': zero axis");
    b.axis.normalize();
    b.lower = j->limits->lower;
    b.upper = j->limits->upper;
    b.effort = j->limits->effort;
    b.velocity = j->limits->velocity;
    if (!(b.lower < b.upper) || !(b.effort > 0.0)) {
      throw std::runtime_error("URDF joint '" + j->name +
                               "': limits must satisfy lower < upper and effort > 0");
    }
    const auto child = model->getLink(j->child_link_name);
    CollectBody(*child, Eigen::Isometry3d::Identity(), b, where, b.index);
    FinishInertia(b);
    info.links.push_back(std::move(b));
  }
  if (static_cast<int>(where.size()) != info.urdf_links) {
    throw std::runtime_error("URDF: " + std::to_string(info.urdf_links - where.size()) +
                             " links are not reachable through the listed joints");
  }
  info.total_mass = info.base.mass;
  for (const auto& l : info.links) info.total_mass += l.mass;
  return info;
}

BuiltMultiBody::~BuiltMultiBody() = default;

namespace {

btTransform InertialFrame(const BuiltLink& b) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = b.principal_axes;
  t.translation() = b.com;
  return ToBt(t);
}

btCollisionShape* CompoundFor(const BuiltLink& b, const btTransform& inertial,
                              std::vector<std::unique_ptr<btCollisionShape>>& shapes) {
  if (b.collisions.empty()) return nullptr;
  auto* compound = new btCompoundShape(/*enableDynamicAabbTree=*/false,
                                       static_cast<int>(b.collisions.size()));
  for (const auto& p : b.collisions) {
    btCollisionShape* s = MakeShape(p, shapes);
    compound->addChildShape(inertial.inverse() * ToBt(p.origin), s);
  }
  shapes.emplace_back(compound);
  return compound;
}

}  // namespace

std::unique_ptr<BuiltMultiBody> BuildMultiBody(const RobotInfo& info) {
  auto out = std::make_unique<BuiltMultiBody>();
  out->info = info;
  const int n = static_cast<int>(info.links.size());
  out->base_inertial = InertialFrame(info.base);
  out->body = std::make_unique<btMultiBody>(n, info.base.mass, ToBt(info.base.principal_inertia),
                                            /*fixedBase=*/false, /*canSleep=*/false);
  out->link_inertial.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const BuiltLink& b = info.links[static_cast<std::size_t>(i)];
    if (b.parent >= i) throw std::runtime_error("joint '" + b.joint + "' precedes its parent");
    const btTransform parent_inertial =
        b.parent < 0 ? out->base_inertial : out->link_inertial[static_cast<std::size_t>(b.parent)];
    const btTransform inertial = InertialFrame(b);
    out->link_inertial[static_cast<std::size_t>(i)] = inertial;
    // As bullet3's URDF2Bullet.cpp: the joint frame in the parent's and in this body's
    // inertial (Bullet link) frame.
    const btTransform offset_in_a = parent_inertial.inverse() * ToBt(b.joint_origin);
    const btTransform offset_in_b = inertial.inverse();
    const btQuaternion parent_rot_to_this =
        offset_in_b.getRotation() * offset_in_a.inverse().getRotation();
    out->body->setupRevolute(i, b.mass, ToBt(b.principal_inertia), b.parent, parent_rot_to_this,
                             quatRotate(offset_in_b.getRotation(), ToBt(b.axis)),
                             offset_in_a.getOrigin(), -offset_in_b.getOrigin(),
                             /*disableParentCollision=*/true);
  }
  out->body->finalizeMultiDof();
  // Base and link colliders (compound of the URDF primitives, in the Bullet link frame).
  if (btCollisionShape* s = CompoundFor(info.base, out->base_inertial, out->shapes)) {
    out->base_collider = std::make_unique<btMultiBodyLinkCollider>(out->body.get(), -1);
    out->base_collider->setCollisionShape(s);
    out->body->setBaseCollider(out->base_collider.get());
  }
  out->link_colliders.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const BuiltLink& b = info.links[static_cast<std::size_t>(i)];
    if (btCollisionShape* s =
            CompoundFor(b, out->link_inertial[static_cast<std::size_t>(i)], out->shapes)) {
      auto col = std::make_unique<btMultiBodyLinkCollider>(out->body.get(), i);
      col->setCollisionShape(s);
      out->body->getLink(i).m_collider = col.get();
      out->link_colliders[static_cast<std::size_t>(i)] = std::move(col);
    }
    out->limits.push_back(
        std::make_unique<btMultiBodyJointLimitConstraint>(out->body.get(), i, b.lower, b.upper));
  }
  return out;
}

}  // namespace spot_sim::internal
