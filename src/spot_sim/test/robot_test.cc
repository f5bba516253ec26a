// The simulated robot through its interface: sensors at rest, command latency, the friction
// cone, the payload, a push and self collision between legs.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>
#include <spot_kinematics/data.h>
#include <spot_kinematics/kinematics.h>

#include "spot_sim/simulator.h"
#include "test_util.h"

namespace spot_sim {
namespace {

using test::model;

Vector12d NominalQ() {
  Vector12d q;
  for (int l = 0; l < 4; ++l) q.segment<3>(3 * l) << 0.0, 1.04, -1.8;
  return q;
}

/// The nominal stance standing on one big stone at z = 0 (feet just touching).
Eigen::Isometry3d StandingBase() {
  spot_kinematics::Data d(model());
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  const auto& feet = spot_kinematics::FootPositions(model(), d, base, NominalQ());
  base.translation().z() = model().foot_radius - feet[0].z() + 1e-4;
  return base;
}

spot_control::JointCommand HoldCommand(const Vector12d& q, double kp = 2000.0, double kd = 100.0) {
  spot_control::JointCommand c;
  c.q = q;
  c.kp.setConstant(kp);
  c.kd.setConstant(kd);
  return c;
}

/// Stands `seconds` holding the nominal joints; returns the mean of f(sim) over the last half.
template <class F>
double StandAndAverage(Simulator& sim, double seconds, F f) {
  sim.reset(StandingBase(), NominalQ());
  const int n = static_cast<int>(std::lround(seconds / sim.options().world.time_step));
  double sum = 0.0;
  int count = 0;
  for (int i = 0; i < n; ++i) {
    sim.SetCommand(HoldCommand(NominalQ()));
    sim.step();
    if (i >= n / 2) {
      sum += f(sim);
      ++count;
    }
  }
  return sum / count;
}

terrain_io::Stone ground() { return test::square("ground", -2.0, 2.0, -2.0, 2.0); }

TEST(Robot, SensorsAtRestReadGravityNoRotationAndFourContacts) {
  SimOptions so;
  so.sensors.encoder_noise = 1e-3;
  Simulator sim({ground()}, so);
  double var = 0.0;
  const double gz = StandAndAverage(sim, 1.0, [&](const Simulator& s) {
    const double e = s.sensors().q(4) - s.ground_truth().q(4);
    var += e * e;
    return s.sensors().imu.linear_acceleration.z();
  });
  EXPECT_NEAR(gz, 9.81, 0.05);  // specific force: up, g
  const double std_q = std::sqrt(var / 250.0);
  EXPECT_NEAR(std_q, 1e-3, 2e-4);  // 250 samples: the std's own spread is ~4.5 %
  for (bool c : sim.sensors().foot_contact) EXPECT_TRUE(c);
  EXPECT_LT(sim.sensors().imu.angular_velocity.norm(), 0.02);  // 2 mrad/s noise per axis
}

TEST(Robot, CommandLatencyDelaysTheServoByWholeSteps) {
  SimOptions so;
  so.servo.command_latency = 0.010;  // 5 steps of 2 ms
  Simulator sim({ground()}, so);
  sim.reset(StandingBase(), NominalQ());
  spot_control::JointCommand c = HoldCommand(NominalQ());
  for (int i = 0; i < 200; ++i) {
    sim.SetCommand(c);
    sim.step();
  }
  const double tau0 = sim.ground_truth().tau(0);
  c.tau_ff(0) = 10.0;  // +10 N m on the front-left hip_x, from now on
  int first_change = -1;
  for (int i = 0; i < 20; ++i) {
    sim.SetCommand(c);
    sim.step();
    if (first_change < 0 && std::abs(sim.ground_truth().tau(0) - tau0) > 3.0) first_change = i;
  }
  EXPECT_EQ(first_change, 5);  // the command sent before step 0 acts from step 5 on
  SimOptions now;
  Simulator sim0({ground()}, now);
  sim0.reset(StandingBase(), NominalQ());
  c.tau_ff(0) = 0.0;
  for (int i = 0; i < 200; ++i) {
    sim0.SetCommand(c);
    sim0.step();
  }
  const double t0 = sim0.ground_truth().tau(0);
  c.tau_ff(0) = 10.0;
  sim0.SetCommand(c);
  sim0.step();
  EXPECT_GT(std::abs(sim0.ground_truth().tau(0) - t0), 3.0);  // no latency: at once
}

/// Pushes the standing robot diagonally with more than the friction can hold: the feet slide;
/// returns the largest |f_t| / f_n over the feet carrying > 50 N after the slide began.
double SlidingFrictionRatio(bool cone) {
  SimOptions so;
  so.contact.cone_friction = cone;
  so.contact.friction = 0.5;
  const double m = model().total_mass;
  const double f = 0.9 * m * 9.81 / std::sqrt(2.0);  // |F| = 0.9 m g > mu m g on the diagonal
  so.perturbation.pushes.push_back({0.2, 10.0, f, f, 0.0});
  Simulator sim({ground()}, so);
  sim.reset(StandingBase(), NominalQ());
  double worst = 0.0;
  for (int i = 0; i < 300; ++i) {
    sim.SetCommand(HoldCommand(NominalQ(), 4000.0, 200.0));
    sim.step();
    if (sim.ground_truth().time < 0.35) continue;
    for (int l = 0; l < 4; ++l) {
      const Eigen::Vector3d& fl = sim.ground_truth().foot_force[static_cast<std::size_t>(l)];
      if (fl.z() > 50.0) worst = std::max(worst, fl.head<2>().norm() / fl.z());
    }
  }
  return worst;
}

// Cone: no foot force outside |f_t| <= mu f_n in any direction; the box allows sqrt(2) mu on
// the diagonal (issue 11 measured 1.13 at mu 0.8).
TEST(Robot, FrictionIsAConeNotABox) {
  const double cone = SlidingFrictionRatio(true), box = SlidingFrictionRatio(false);
  std::printf("max |f_t|/f_n sliding diagonally at mu 0.5: cone %.3f, box %.3f\n", cone, box);
  EXPECT_LE(cone, 0.5 * 1.03);
  EXPECT_GT(cone, 0.45);  // it does slide at the limit
  EXPECT_GT(box, 0.5 * 1.2);
}

double SumFz(const Simulator& s) {
  double z = 0.0;
  for (const auto& f : s.ground_truth().foot_force) z += f.z();
  return z;
}
double CopX(const Simulator& s) {
  double z = 0.0, zx = 0.0;
  for (int l = 0; l < 4; ++l) {
    const auto L = static_cast<std::size_t>(l);
    z += s.ground_truth().foot_force[L].z();
    zx += s.ground_truth().foot_force[L].z() * s.ground_truth().foot_position[L].x();
  }
  return zx / z;
}

// The payload's weight reaches the ground, at its offset (centre of pressure moves by
// m_p x_off / (M + m_p)).
TEST(Robot, PayloadWeighsWhereItSits) {
  const double M = model().total_mass;
  Simulator plain({ground()});
  const double w0 = StandAndAverage(plain, 1.0, SumFz);
  const double cop0 = StandAndAverage(plain, 1.0, CopX);
  SimOptions so;
  so.perturbation.payload_mass = 10.0;
  so.perturbation.payload_offset_x = 0.2;
  Simulator loaded({ground()}, so);
  const double w1 = StandAndAverage(loaded, 1.0, SumFz);
  const double cop1 = StandAndAverage(loaded, 1.0, CopX);
  EXPECT_NEAR(w0, M * 9.81, 0.01 * M * 9.81);
  EXPECT_NEAR(w1, (M + 10.0) * 9.81, 0.01 * M * 9.81);
  EXPECT_NEAR(cop1 - cop0, 10.0 * 0.2 / (M + 10.0), 0.005);
}

// A lateral push is carried by the feet (the body is held by the stiff legs).
TEST(Robot, PushIsFeltAtTheFeet) {
  SimOptions so;
  so.perturbation.pushes.push_back({0.5, 0.5, 0.0, 100.0, 0.0});
  Simulator sim({ground()}, so);
  sim.reset(StandingBase(), NominalQ());
  double fy = 0.0;
  int n = 0;
  for (int i = 0; i < 500; ++i) {
    sim.SetCommand(HoldCommand(NominalQ()));
    sim.step();
    const double t = sim.ground_truth().time;
    if (t > 0.8 && t < 1.0) {
      for (const auto& f : sim.ground_truth().foot_force) fy += f.y();
      ++n;
    }
  }
  EXPECT_NEAR(fy / n, -100.0, 10.0);
}

// Swinging the front-left leg inward (hip_x to its limit) drives its lower leg into the
// front-right leg: a self collision; without self collision the legs pass through.
TEST(Robot, LegsCollideWithEachOther) {
  for (bool on : {true, false}) {
    SimOptions so;
    so.contact.self_collision = on;
    Simulator sim({}, so);  // in the air over the pit: only the legs can touch
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.translation().z() = 3.0;
    sim.reset(base, NominalQ());
    Vector12d q = NominalQ();
    q(0) = -0.78;  // front-left hip_x: foot toward the right
    q(3) = 0.78;   // front-right hip_x: foot toward the left
    bool collided = false;
    for (int i = 0; i < 200 && !collided; ++i) {
      sim.SetCommand(HoldCommand(q));
      sim.step();
      collided = sim.ground_truth().self_collision;
    }
    EXPECT_EQ(collided, on);
    if (on) std::printf("self collision: %s\n", sim.ground_truth().self_collision_links.c_str());
  }
}

}  // namespace
}  // namespace spot_sim
