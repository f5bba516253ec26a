#include "spot_sim/simulator.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <random>
#include <stdexcept>

#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include <spot_io/file.h>
#include <spot_kinematics/data.h>
#include <spot_kinematics/kinematics.h>

#include "multibody_builder.h"
#include "pd_joint_constraint.h"

namespace spot_sim {

using internal::FromBt;
using internal::ToBt;
using spot_kinematics::Leg;

const char* ToString(PdMode mode) {
  return mode == PdMode::kImplicit ? "implicit" : "explicit";
}

Push RandomLateralPush(double force, double duration, double t0, double t1, unsigned long seed) {
  std::mt19937_64 rng(seed);
  const double hi = std::max(t0, t1 - duration);
  Push push;
  push.start = std::uniform_real_distribution<double>(t0, hi)(rng);
  push.duration = duration;
  push.force_x = 0.0;
  push.force_y = (rng() % 2 == 0 ? 1.0 : -1.0) * std::abs(force);
  push.force_z = 0.0;
  return push;
}

namespace {

constexpr int kStoneTag = 1;
constexpr int kFloorTag = 2;

}  // namespace

struct Simulator::Impl {
  SimOptions opt;
  std::vector<terrain_io::Stone> stones;
  spot_kinematics::Model model;
  spot_kinematics::Data data;
  std::unique_ptr<internal::BuiltMultiBody> robot;

  std::unique_ptr<btDefaultCollisionConfiguration> config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btMultiBodyConstraintSolver> solver;
  std::unique_ptr<btMultiBodyDynamicsWorld> world;
  std::vector<std::unique_ptr<btCollisionShape>> static_shapes;
  std::vector<std::unique_ptr<btCollisionObject>> static_objects;
  std::vector<std::unique_ptr<internal::PdJointConstraint>> pd;
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_m;

  spot_control::JointCommand cmd;                 // what the servo executes now
  std::deque<std::pair<double, spot_control::JointCommand>> pending;  // (effective time, command)
  Vector12d explicit_tau = Vector12d::Zero();
  RobotState state;
  spot_control::SensorData sensed;
  std::mt19937_64 rng;
  std::normal_distribution<double> gauss{0.0, 1.0};
  Eigen::Vector3d prev_base_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d payload_offset = Eigen::Vector3d::Zero();  // body frame, from the base CoM

  // Robot-robot pairs only between upper/lower legs of different legs (q index / 3 is the leg).
  struct LegPairFilter final : btOverlapFilterCallback {
    const btMultiBody* robot = nullptr;
    bool needBroadphaseCollision(btBroadphaseProxy* a, btBroadphaseProxy* b) const override {
      if ((a->m_collisionFilterGroup & b->m_collisionFilterMask) == 0 ||
          (b->m_collisionFilterGroup & a->m_collisionFilterMask) == 0) {
        return false;
      }
      const auto* ca = btMultiBodyLinkCollider::upcast(static_cast<btCollisionObject*>(a->m_clientObject));
      const auto* cb = btMultiBodyLinkCollider::upcast(static_cast<btCollisionObject*>(b->m_clientObject));
      if (ca == nullptr || cb == nullptr) return true;  // robot-stone (or static-static, masked)
      if (ca->m_multiBody != robot || cb->m_multiBody != robot) return true;
      // The body and the hip links (q index 0, 3, 6, 9: small, next to the body, their AABBs
      // overlap the neighbour's all the time) take no part; upper and lower legs of different
      // legs collide.
      if (ca->m_link < 0 || cb->m_link < 0 || ca->m_link % 3 == 0 || cb->m_link % 3 == 0) return false;
      return ca->m_link / 3 != cb->m_link / 3;
    }
  };
  LegPairFilter leg_filter;
  std::vector<ForbiddenContact> forbidden;
  std::array<int, kNumLegs> foot_link{};  // Bullet link carrying each foot sphere

  Impl(const std::vector<terrain_io::Stone>& s, const SimOptions& o)
      : opt(o),
        stones(s),
        model(spot_kinematics::LoadModel(o.urdf_path.empty() ? spot_kinematics::DefaultUrdfPath()
                                                             : o.urdf_path)),
        data(model),
        rng(o.sensors.seed) {
    if (!(opt.world.time_step > 0.0)) throw std::invalid_argument("time step must be positive");
    if (!(opt.servo.joint_damping >= 0.0) || !(opt.servo.command_latency >= 0.0)) {
      throw std::invalid_argument("joint damping and command latency must be >= 0");
    }
    const SensorOptions& so = opt.sensors;
    for (double x : {so.encoder_noise, so.encoder_velocity_noise, so.gyro_noise, so.accel_noise,
                     so.contact_threshold, opt.perturbation.payload_mass}) {
      if (!(x >= 0.0) || !std::isfinite(x)) {
        throw std::invalid_argument("sensor noises, contact threshold and payload mass must be finite and >= 0");
      }
    }
    for (const Push& p : opt.perturbation.pushes) {
      if (!std::isfinite(p.start) || !(p.duration >= 0) || !std::isfinite(p.force_x) ||
          !std::isfinite(p.force_y) || !std::isfinite(p.force_z)) {
        throw std::invalid_argument("a push needs a finite start, duration >= 0 and a finite force");
      }
    }
    const std::string urdf = spot_io::ReadFile(
        opt.urdf_path.empty() ? spot_kinematics::DefaultUrdfPath() : opt.urdf_path, "URDF",
        std::size_t{16} << 20);
    std::vector<std::string> order(model.joint_names.begin(), model.joint_names.end());
    robot = internal::BuildMultiBody(internal::DescribeUrdf(urdf, order));
    for (Leg leg : spot_kinematics::kAllLegs) {
      const int body = model.leg(leg).bodies[2];
      foot_link[spot_kinematics::LegIndex(leg)] = model.bodies[static_cast<std::size_t>(body)].q_index;
    }

    config = std::make_unique<btDefaultCollisionConfiguration>();
    dispatcher = std::make_unique<btCollisionDispatcher>(config.get());
    broadphase = std::make_unique<btDbvtBroadphase>();
    solver = std::make_unique<btMultiBodyConstraintSolver>();
    world = std::make_unique<btMultiBodyDynamicsWorld>(dispatcher.get(), broadphase.get(),
                                                       solver.get(), config.get());
    world->setGravity(btVector3(0, 0, -opt.world.gravity));
    btContactSolverInfo& si = world->getSolverInfo();
    si.m_numIterations = opt.world.solver_iterations;
    si.m_erp = opt.world.joint_limit_erp;
    si.m_erp2 = opt.world.contact_erp;
    si.m_frictionERP = opt.world.friction_erp;
    si.m_linearSlop = opt.world.linear_slop;
    si.m_warmstartingFactor = opt.world.warmstarting;
    si.m_leastSquaresResidualThreshold = opt.world.residual_threshold;
    si.m_restitution = opt.contact.restitution;
    si.m_articulatedWarmstartingFactor = opt.world.articulated_warmstarting;
    si.m_solverMode = SOLVER_USE_WARMSTARTING | SOLVER_USE_2_FRICTION_DIRECTIONS;
    if (opt.world.articulated_warmstarting > 0) si.m_solverMode |= SOLVER_USE_ARTICULATED_WARMSTARTING;
    if (!opt.contact.cone_friction) si.m_solverMode |= SOLVER_DISABLE_IMPLICIT_CONE_FRICTION;

    // Stones: convex prisms from the polygon down to the pit floor; the floor plane below.
    for (std::size_t i = 0; i < stones.size(); ++i) {
      const terrain_io::Stone& st = stones[i];
      const double m = opt.contact.stone_margin;
      const double top = st.z() - m, bottom = std::min(opt.world.pit_floor_z, st.z() - 0.5) + m;
      auto hull = std::make_unique<btConvexHullShape>();
      for (const Eigen::Vector2d& p : st.vertices()) {
        hull->addPoint(btVector3(p.x(), p.y(), top), false);
        hull->addPoint(btVector3(p.x(), p.y(), bottom), false);
      }
      hull->recalcLocalAabb();
      hull->setMargin(m);
      hull->initializePolyhedralFeatures();
      auto obj = std::make_unique<btCollisionObject>();
      obj->setCollisionShape(hull.get());
      obj->setFriction(opt.contact.friction);
      obj->setRestitution(opt.contact.restitution);
      obj->setUserIndex(static_cast<int>(i));
      obj->setUserIndex2(kStoneTag);
      world->addCollisionObject(obj.get(), btBroadphaseProxy::StaticFilter,
                                btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);
      static_shapes.push_back(std::move(hull));
      static_objects.push_back(std::move(obj));
    }
    {
      auto plane = std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), opt.world.pit_floor_z);
      auto obj = std::make_unique<btCollisionObject>();
      obj->setCollisionShape(plane.get());
      obj->setFriction(opt.contact.friction);
      obj->setUserIndex(-1);
      obj->setUserIndex2(kFloorTag);
      world->addCollisionObject(obj.get(), btBroadphaseProxy::StaticFilter,
                                btBroadphaseProxy::AllFilter ^ btBroadphaseProxy::StaticFilter);
      static_shapes.push_back(std::move(plane));
      static_objects.push_back(std::move(obj));
    }

    // The robot: no link damping (btMultiBody's default is 0.04), no sleep; self collision
    // between the legs only (LegPairFilter).
    btMultiBody* mb = robot->body.get();
    mb->setLinearDamping(0.0);
    mb->setAngularDamping(0.0);
    mb->setHasSelfCollision(opt.contact.self_collision);
    const int robot_mask = opt.contact.self_collision
                               ? (btBroadphaseProxy::StaticFilter | btBroadphaseProxy::DefaultFilter)
                               : btBroadphaseProxy::StaticFilter;
    leg_filter.robot = mb;
    world->getPairCache()->setOverlapFilterCallback(&leg_filter);
    // The payload (PerturbationOptions): mass and parallel-axis inertia on the base.
    if (opt.perturbation.payload_mass > 0) {
      const double m = opt.perturbation.payload_mass;
      payload_offset = Eigen::Vector3d(opt.perturbation.payload_offset_x,
                                       opt.perturbation.payload_offset_y,
                                       opt.perturbation.payload_offset_z);
      // In the base's principal frame (Bullet's base frame): r_p = A^T r.
      const Eigen::Vector3d rp = robot->info.base.principal_axes.transpose() * payload_offset;
      const Eigen::Matrix3d dI = m * (rp.squaredNorm() * Eigen::Matrix3d::Identity() - rp * rp.transpose());
      const btVector3 I0 = mb->getBaseInertia();
      mb->setBaseMass(mb->getBaseMass() + m);
      mb->setBaseInertia(btVector3(I0.x() + dI(0, 0), I0.y() + dI(1, 1), I0.z() + dI(2, 2)));
    }
    mb->setUseGyroTerm(true);
    mb->setCanSleep(false);
    world->addMultiBody(mb, btBroadphaseProxy::DefaultFilter, btBroadphaseProxy::StaticFilter);
    auto add_collider = [&](btMultiBodyLinkCollider* c) {
      if (c == nullptr) return;
      c->setFriction(1.0);
      c->setRestitution(opt.contact.restitution);
      c->setActivationState(DISABLE_DEACTIVATION);
      world->addCollisionObject(c, btBroadphaseProxy::DefaultFilter, robot_mask);
    };
    add_collider(robot->base_collider.get());
    for (auto& c : robot->link_colliders) add_collider(c.get());
    limit_active.assign(robot->limits.size(), false);
    UpdateLimits();
    if (opt.servo.mode == PdMode::kImplicit) {
      for (int i = 0; i < kNumJoints; ++i) {
        pd.push_back(std::make_unique<internal::PdJointConstraint>(mb, i, model.effort_limit(i)));
        pd.back()->finalizeMultiDof();
        world->addMultiBodyConstraint(pd.back().get());
      }
    }
    reset(Eigen::Isometry3d::Identity(), Vector12d::Zero(), Vector12d::Zero());
  }

  ~Impl() {
    for (auto& c : pd) world->removeMultiBodyConstraint(c.get());
    for (std::size_t i = 0; i < robot->limits.size(); ++i) {
      if (limit_active[i]) world->removeMultiBodyConstraint(robot->limits[i].get());
    }
    if (robot->base_collider) world->removeCollisionObject(robot->base_collider.get());
    for (auto& c : robot->link_colliders) {
      if (c) world->removeCollisionObject(c.get());
    }
    world->removeMultiBody(robot->body.get());
    for (auto& o : static_objects) world->removeCollisionObject(o.get());
  }

  // A joint-limit constraint (2 solver rows) is in the world only while its joint is within
  // kLimitBand of a limit: far from the limits the rows are inactive anyway, but they would cost
  // a third of the solver time.
  static constexpr double kLimitBand = 0.05;  // rad; 17.6 rad/s x 1 ms = 0.018 rad per step at most
  std::vector<bool> limit_active;
  void UpdateLimits() {
    const btMultiBody* mb = robot->body.get();
    for (int i = 0; i < kNumJoints; ++i) {
      const auto I = static_cast<std::size_t>(i);
      const double q = mb->getJointPos(i);
      const bool near = q < model.q_lower(i) + kLimitBand || q > model.q_upper(i) - kLimitBand;
      if (near && !limit_active[I]) world->addMultiBodyConstraint(robot->limits[I].get());
      if (!near && limit_active[I]) world->removeMultiBodyConstraint(robot->limits[I].get());
      limit_active[I] = near;
    }
  }

  void SyncTransforms() {
    btMultiBody* mb = robot->body.get();
    scratch_q.resize(mb->getNumLinks() + 1);
    scratch_m.resize(mb->getNumLinks() + 1);
    mb->forwardKinematics(scratch_q, scratch_m);
    mb->updateCollisionObjectWorldTransforms(scratch_q, scratch_m);
  }

  void reset(const Eigen::Isometry3d& base, const Vector12d& q, const Vector12d& v) {
    if (!base.matrix().allFinite() || !q.allFinite() || !v.allFinite()) {
      throw std::invalid_argument("reset: non-finite state");
    }
    btMultiBody* mb = robot->body.get();
    mb->setBaseWorldTransform(ToBt(base) * robot->base_inertial);
    mb->setBaseVel(btVector3(0, 0, 0));
    mb->setBaseOmega(btVector3(0, 0, 0));
    for (int i = 0; i < kNumJoints; ++i) {
      mb->setJointPos(i, q(i));
      mb->setJointVel(i, v(i));
    }
    SyncTransforms();
    if (!limit_active.empty()) UpdateLimits();
    // Forget contacts of the previous placement (warm-starting impulses, cached manifolds).
    for (auto& c : robot->link_colliders) {
      if (c) world->getBroadphase()->getOverlappingPairCache()->cleanProxyFromPairs(
          c->getBroadphaseHandle(), dispatcher.get());
    }
    if (robot->base_collider) {
      world->getBroadphase()->getOverlappingPairCache()->cleanProxyFromPairs(
          robot->base_collider->getBroadphaseHandle(), dispatcher.get());
    }
    world->updateAabbs();
    cmd = spot_control::JointCommand();
    cmd.q = q;
    cmd.v = v;
    pending.clear();
    state = RobotState();
    forbidden.clear();
    ReadState(0.0);
    prev_base_velocity = state.base_linear_velocity;
    ReadSensors(0.0);
  }

  void SetCommand(const spot_control::JointCommand& c) {
    if (!c.q.allFinite() || !c.v.allFinite() || !c.tau_ff.allFinite() || !c.kp.allFinite() ||
        !c.kd.allFinite()) {
      throw std::invalid_argument("SetCommand: non-finite command");
    }
    if ((c.kp.array() < 0).any() || (c.kd.array() < 0).any()) {
      throw std::invalid_argument("SetCommand: negative gain");
    }
    if (opt.servo.command_latency <= 0) {
      cmd = c;
      return;
    }
    pending.emplace_back(state.time + opt.servo.command_latency, c);
  }

  // Sensors from the true state: noise and biases, contact switches from the normal force.
  void ReadSensors(double dt) {
    const SensorOptions& so = opt.sensors;
    spot_control::SensorData& s = sensed;
    s.time = state.time;
    for (int i = 0; i < kNumJoints; ++i) {
      s.q(i) = state.q(i) + so.encoder_noise * gauss(rng);
      s.v(i) = state.v(i) + so.encoder_velocity_noise * gauss(rng);
      s.tau(i) = state.tau(i);
    }
    const Eigen::Matrix3d Rt = state.base.linear().transpose();
    Eigen::Vector3d a = Eigen::Vector3d::Zero();
    if (dt > 0) a = (state.base_linear_velocity - prev_base_velocity) / dt;
    prev_base_velocity = state.base_linear_velocity;
    const Eigen::Vector3d f = Rt * (a + Eigen::Vector3d(0, 0, opt.world.gravity));
    const Eigen::Vector3d w = Rt * state.base_angular_velocity;
    for (int i = 0; i < 3; ++i) {
      s.imu.angular_velocity(i) = w(i) + so.gyro_bias + so.gyro_noise * gauss(rng);
      s.imu.linear_acceleration(i) = f(i) + so.accel_bias + so.accel_noise * gauss(rng);
    }
    for (int l = 0; l < kNumLegs; ++l) {
      const auto L = static_cast<std::size_t>(l);
      s.foot_contact[L] = state.foot_contact[L] && state.foot_force[L].z() > so.contact_threshold;
    }
  }

  void ApplyControl() {
    while (!pending.empty() && pending.front().first <= state.time + 1e-12) {
      cmd = pending.front().second;
      pending.pop_front();
    }
    btMultiBody* mb = robot->body.get();
    const ServoOptions& c = opt.servo;
    for (int i = 0; i < kNumJoints; ++i) {
      const double q = mb->getJointPos(i), v = mb->getJointVel(i);
      double extra = -c.joint_damping * v;
      if (c.mode == PdMode::kExplicit) {
        const double lim = model.effort_limit(i);
        const double tau = std::clamp(
            cmd.kp(i) * (cmd.q(i) - q) + cmd.kd(i) * (cmd.v(i) - v) + cmd.tau_ff(i), -lim, lim);
        extra += tau;
      } else {
        pd[static_cast<std::size_t>(i)]->SetTarget(cmd.q(i), cmd.v(i), cmd.tau_ff(i), cmd.kp(i), cmd.kd(i));
      }
      explicit_tau(i) = extra;
      if (extra != 0.0) mb->addJointTorque(i, extra);
    }
  }

  void ApplyPerturbations() {
    btMultiBody* mb = robot->body.get();
    const PerturbationOptions& p = opt.perturbation;
    if (p.payload_mass > 0) {
      const Eigen::Vector3d r = state.base.linear() * payload_offset;
      const Eigen::Vector3d tau = r.cross(Eigen::Vector3d(0, 0, -p.payload_mass * opt.world.gravity));
      mb->addBaseTorque(ToBt(tau));
    }
    for (const Push& push : p.pushes) {
      if (state.time + 1e-12 >= push.start && state.time < push.start + push.duration - 1e-12) {
        mb->addBaseForce(btVector3(push.force_x, push.force_y, push.force_z));
      }
    }
  }

  void step() {
    UpdateLimits();
    ApplyControl();
    ApplyPerturbations();
    world->stepSimulation(opt.world.time_step, 0, opt.world.time_step);
    ReadState(state.time + opt.world.time_step);
    ReadSensors(opt.world.time_step);
  }

  void ReadState(double t) {
    btMultiBody* mb = robot->body.get();
    state.time = t;
    const btTransform bi = mb->getBaseWorldTransform();
    state.base = FromBt(bi * robot->base_inertial.inverse());
    const Eigen::Vector3d w = FromBt(mb->getBaseOmega());
    const Eigen::Vector3d v_com = FromBt(mb->getBaseVel());
    state.base_angular_velocity = w;
    state.base_linear_velocity = v_com + w.cross(state.base.translation() - FromBt(bi.getOrigin()));
    for (int i = 0; i < kNumJoints; ++i) {
      state.q(i) = mb->getJointPos(i);
      state.v(i) = mb->getJointVel(i);
      state.tau(i) = explicit_tau(i) + (pd.empty() || t == 0.0 ? 0.0
                                         : pd[static_cast<std::size_t>(i)]->AppliedTorque(opt.world.time_step));
    }
    const auto& feet = spot_kinematics::FootPositions(model, data, state.base, state.q);
    for (int l = 0; l < kNumLegs; ++l) {
      state.foot_position[static_cast<std::size_t>(l)] = feet[static_cast<std::size_t>(l)];
      state.foot_contact[static_cast<std::size_t>(l)] = false;
      state.foot_stone[static_cast<std::size_t>(l)] = -1;
      state.foot_force[static_cast<std::size_t>(l)].setZero();
      state.foot_friction_ratio[static_cast<std::size_t>(l)] = 0.0;
    }
    forbidden.clear();
    state.self_collision = false;
    state.self_collision_links.clear();
    if (t == 0.0) return;
    const double dt = opt.world.time_step;
    const int n = dispatcher->getNumManifolds();
    for (int m = 0; m < n; ++m) {
      const btPersistentManifold* man = dispatcher->getManifoldByIndexInternal(m);
      const btCollisionObject* a = man->getBody0();
      const btCollisionObject* b = man->getBody1();
      const btMultiBodyLinkCollider* ra = btMultiBodyLinkCollider::upcast(a);
      const btMultiBodyLinkCollider* rb = btMultiBodyLinkCollider::upcast(b);
      if (ra != nullptr && rb != nullptr) {  // robot-robot: two legs (LegPairFilter)
        for (int p = 0; p < man->getNumContacts(); ++p) {
          if (man->getContactPoint(p).getDistance() > 0.0) continue;
          if (!state.self_collision) {
            state.self_collision = true;
            state.self_collision_links =
                robot->info.links[static_cast<std::size_t>(ra->m_link)].name + " / " +
                robot->info.links[static_cast<std::size_t>(rb->m_link)].name;
          }
          break;
        }
        continue;
      }
      if (ra == nullptr && rb == nullptr) continue;  // static-static
      const bool robot_is_a = ra != nullptr;
      const btMultiBodyLinkCollider* rc = robot_is_a ? ra : rb;
      const btCollisionObject* other = robot_is_a ? b : a;
      const bool floor = other->getUserIndex2() == kFloorTag;
      const int stone = floor ? -1 : other->getUserIndex();
      for (int p = 0; p < man->getNumContacts(); ++p) {
        const btManifoldPoint& pt = man->getContactPoint(p);
        const Eigen::Vector3d on_robot =
            FromBt(robot_is_a ? pt.getPositionWorldOnA() : pt.getPositionWorldOnB());
        int leg = -1;
        for (int l = 0; l < kNumLegs; ++l) {
          if (rc->m_link == foot_link[static_cast<std::size_t>(l)] &&
              (on_robot - state.foot_position[static_cast<std::size_t>(l)]).norm() <=
                  model.foot_radius + opt.contact.foot_tolerance) {
            leg = l;
          }
        }
        const bool touching = pt.getDistance() <= 0.0 || pt.getAppliedImpulse() > 0.0;
        if (leg >= 0 && !floor) {
          if (pt.getDistance() > opt.contact.contact_distance) continue;
          const auto L = static_cast<std::size_t>(leg);
          // normalWorldOnB points from B to A.
          const Eigen::Vector3d nrm = FromBt(pt.m_normalWorldOnB) * (robot_is_a ? 1.0 : -1.0);
          const Eigen::Vector3d t1 = FromBt(pt.m_lateralFrictionDir1) * (robot_is_a ? 1.0 : -1.0);
          const Eigen::Vector3d t2 = FromBt(pt.m_lateralFrictionDir2) * (robot_is_a ? 1.0 : -1.0);
          state.foot_force[L] += (pt.getAppliedImpulse() * nrm + pt.m_appliedImpulseLateral1 * t1 +
                                  pt.m_appliedImpulseLateral2 * t2) / dt;
          if (pt.getAppliedImpulse() >= 5.0 * dt) {
            state.foot_friction_ratio[L] = std::max(
                state.foot_friction_ratio[L],
                std::hypot(pt.m_appliedImpulseLateral1, pt.m_appliedImpulseLateral2) / pt.getAppliedImpulse());
          }
          state.foot_contact[L] = true;
          state.foot_stone[L] = stone;
        } else if (touching) {
          ForbiddenContact f;
          f.link = leg >= 0 ? "foot of " + std::string(spot_kinematics::LegName(spot_kinematics::kAllLegs[static_cast<std::size_t>(leg)]))
                            : (rc->m_link < 0 ? robot->info.base.name
                                              : robot->info.links[static_cast<std::size_t>(rc->m_link)].name);
          f.stone = stone;
          f.point = on_robot;
          forbidden.push_back(std::move(f));
        }
      }
    }
  }

  [[nodiscard]] btTransform BulletFrame(int link) const {
    const btMultiBody* mb = robot->body.get();
    if (link < 0) return mb->getBaseWorldTransform();
    return mb->getLink(link).m_cachedWorldTransform;
  }
};

Simulator::Simulator(const std::vector<terrain_io::Stone>& stones, const SimOptions& options)
    : impl_(std::make_unique<Impl>(stones, options)) {}
Simulator::~Simulator() = default;

void Simulator::reset(const Eigen::Isometry3d& base, const Vector12d& q, const Vector12d& v) {
  impl_->reset(base, q, v);
}

void Simulator::SetCommand(const spot_control::JointCommand& command) { impl_->SetCommand(command); }

void Simulator::step() { impl_->step(); }
const spot_control::SensorData& Simulator::sensors() const { return impl_->sensed; }
const RobotState& Simulator::ground_truth() const { return impl_->state; }
const std::vector<ForbiddenContact>& Simulator::forbidden_contacts() const { return impl_->forbidden; }
const spot_kinematics::Model& Simulator::model() const { return impl_->model; }
const RobotInfo& Simulator::robot_info() const { return impl_->robot->info; }
const SimOptions& Simulator::options() const { return impl_->opt; }
const std::vector<terrain_io::Stone>& Simulator::stones() const { return impl_->stones; }

Eigen::Isometry3d Simulator::BulletLinkPose(int link) const {
  const btTransform inertial =
      link < 0 ? impl_->robot->base_inertial
               : impl_->robot->link_inertial.at(static_cast<std::size_t>(link));
  return FromBt(impl_->BulletFrame(link) * inertial.inverse());
}

double Simulator::BulletLinkMass(int link) const {
  const btMultiBody* mb = impl_->robot->body.get();
  return link < 0 ? mb->getBaseMass() : mb->getLinkMass(link);
}

Eigen::Matrix3d Simulator::BulletLinkInertiaWorld(int link) const {
  const btMultiBody* mb = impl_->robot->body.get();
  const Eigen::Vector3d d = FromBt(link < 0 ? mb->getBaseInertia() : mb->getLinkInertia(link));
  const Eigen::Matrix3d R = FromBt(impl_->BulletFrame(link)).linear();
  return R * d.asDiagonal() * R.transpose();
}

Eigen::Vector3d Simulator::BulletLinkCom(int link) const {
  return FromBt(impl_->BulletFrame(link).getOrigin());
}

}  // namespace spot_sim
