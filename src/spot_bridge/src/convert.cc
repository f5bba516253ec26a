#include "convert.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace spot_bridge {

namespace {
geometry_msgs::msg::Point point(double x, double y, double z) {
  geometry_msgs::msg::Point p;
  p.x(x);
  p.y(y);
  p.z(z);
  return p;
}
geometry_msgs::msg::Point point(const Eigen::Vector3d& v) { return point(v.x(), v.y(), v.z()); }
Eigen::Vector3d vec(const geometry_msgs::msg::Point& p) { return {p.x(), p.y(), p.z()}; }

geometry_msgs::msg::Pose pose(const Eigen::Isometry3d& T) {
  geometry_msgs::msg::Pose p;
  p.position(point(T.translation()));
  const Eigen::Quaterniond q(T.linear());
  p.orientation().x(q.x());
  p.orientation().y(q.y());
  p.orientation().z(q.z());
  p.orientation().w(q.w());
  return p;
}
Eigen::Isometry3d isometry(const geometry_msgs::msg::Pose& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = vec(p.position());
  const auto& o = p.orientation();
  T.linear() = Eigen::Quaterniond(o.w(), o.x(), o.y(), o.z()).normalized().toRotationMatrix();
  return T;
}
std::vector<std::string> JointNames(const spot_kinematics::Model& model) {
  return {model.joint_names.begin(), model.joint_names.end()};
}
void bad(const std::string& what) { throw std::invalid_argument(what); }
}  // namespace

builtin_interfaces::msg::Time ToTime(double seconds) {
  const long long ns = std::llround(seconds * 1e9);
  builtin_interfaces::msg::Time t;
  t.sec(static_cast<int32_t>(ns / 1000000000LL));
  t.nanosec(static_cast<uint32_t>(ns % 1000000000LL));
  return t;
}
double FromTime(const builtin_interfaces::msg::Time& t) { return t.sec() + 1e-9 * t.nanosec(); }
long long Nanoseconds(const builtin_interfaces::msg::Time& t) {
  return static_cast<long long>(t.sec()) * 1000000000LL + t.nanosec();
}

std::vector<std::string> FootNames() {
  std::vector<std::string> n;
  for (auto leg : spot_kinematics::kAllLegs) n.emplace_back(spot_kinematics::LegName(leg));
  return n;
}

spot_gcs_msgs::msg::SteppingStones ToMsg(const terrain_io::Terrain& t) {
  spot_gcs_msgs::msg::SteppingStones m;
  m.header().frame_id("world");
  for (const terrain_io::Stone& s : t.stones) {
    spot_gcs_msgs::msg::Stone sm;
    sm.name(s.name());
    sm.z(s.z());
    for (const Eigen::Vector2d& v : s.vertices()) sm.polygon().push_back(point(v.x(), v.y(), s.z()));
    m.stones().push_back(sm);
  }
  m.start_left(point(t.start.left.x(), t.start.left.y(), 0));
  m.start_right(point(t.start.right.x(), t.start.right.y(), 0));
  for (const Eigen::Vector2d& g : t.goal) m.goal().push_back(point(g.x(), g.y(), 0));
  for (const Eigen::Vector2d& c : t.centerline) m.centerline().push_back(point(c.x(), c.y(), 0));
  return m;
}

terrain_io::Terrain FromMsg(const spot_gcs_msgs::msg::SteppingStones& m) {
  terrain_io::Terrain t;
  for (const auto& sm : m.stones()) {
    std::vector<Eigen::Vector2d> poly;
    for (const auto& p : sm.polygon()) poly.emplace_back(p.x(), p.y());
    t.stones.emplace_back(sm.name(), poly, sm.z());
  }
  t.start.left = {m.start_left().x(), m.start_left().y()};
  t.start.right = {m.start_right().x(), m.start_right().y()};
  for (const auto& g : m.goal()) t.goal.emplace_back(g.x(), g.y());
  for (const auto& c : m.centerline()) t.centerline.emplace_back(c.x(), c.y());
  terrain_io::ValidateTerrain(t, "<topic /terrain>");
  return t;
}

spot_gcs_msgs::msg::FootstepPlan ToMsg(const footstep_planner::FootstepPlan& plan,
                                       const terrain_io::Terrain& terrain) {
  spot_gcs_msgs::msg::FootstepPlan m;
  m.header().frame_id("world");
  m.status(gcs::ToString(plan.status));
  m.cost(plan.cost);
  m.lower_bound(plan.lower_bound);
  m.gap(plan.gap);
  if (!plan.is_success()) return m;
  auto stone = [&](int i) -> const terrain_io::Stone& { return terrain.stones.at(static_cast<std::size_t>(i)); };
  for (const footstep_planner::Stance& s : plan.steps) {
    spot_gcs_msgs::msg::Footstep f;
    f.moved(footstep_planner::ToString(s.moved));
    f.left(point(s.left.x(), s.left.y(), stone(s.left_stone).z()));
    f.right(point(s.right.x(), s.right.y(), stone(s.right_stone).z()));
    f.left_stone(s.left_stone);
    f.right_stone(s.right_stone);
    f.left_stone_name(stone(s.left_stone).name());
    f.right_stone_name(stone(s.right_stone).name());
    m.steps().push_back(f);
  }
  return m;
}

nav_msgs::msg::Path FrontFootPath(const spot_gcs_msgs::msg::FootstepPlan& plan, bool left) {
  nav_msgs::msg::Path p;
  p.header(plan.header());
  for (const auto& s : plan.steps()) {
    geometry_msgs::msg::PoseStamped ps;
    ps.header(plan.header());
    ps.pose().position(left ? s.left() : s.right());
    ps.pose().orientation().w(1.0);
    p.poses().push_back(ps);
  }
  return p;
}

spot_kinematics::PairPlan ToPairPlan(const spot_gcs_msgs::msg::FootstepPlan& m) {
  if (m.steps().empty()) bad("/plan: no steps (status " + m.status() + ")");
  spot_kinematics::PairPlan p;
  p.status = m.status();
  p.cost = m.cost();
  for (std::size_t i = 0; i < m.steps().size(); ++i) {
    const auto& s = m.steps()[i];
    spot_kinematics::PlanStep st;
    st.left = vec(s.left());
    st.right = vec(s.right());
    st.left_stone = s.left_stone_name();
    st.right_stone = s.right_stone_name();
    if (i == 0) {
      if (s.moved() != "none") bad("/plan: steps[0].moved must be none, got '" + s.moved() + "'");
    } else if (s.moved() == "left") {
      st.moved = spot_kinematics::Side::kLeft;
    } else if (s.moved() == "right") {
      st.moved = spot_kinematics::Side::kRight;
    } else {
      bad("/plan: steps[" + std::to_string(i) + "].moved must be left or right, got '" + s.moved() + "'");
    }
    p.steps.push_back(st);
  }
  return p;
}

spot_gcs_msgs::msg::ReferenceTrajectory ToMsg(const spot_control::JointTrajectory& traj,
                                              const spot_kinematics::Model& model) {
  spot_gcs_msgs::msg::ReferenceTrajectory m;
  m.header().frame_id("world");
  m.joint_names(JointNames(model));
  m.t(traj.t);
  for (std::size_t k = 0; k < traj.size(); ++k) {
    for (int j = 0; j < 12; ++j) {
      m.q().push_back(traj.q[k](j));
      m.v().push_back(traj.v[k](j));
    }
  }
  for (const auto& b : traj.base) m.base().push_back(pose(b));
  for (const auto& f : traj.contact_force) {
    for (const auto& v : f) {
      for (int i = 0; i < 3; ++i) m.contact_force().push_back(v(i));
    }
  }
  for (const auto& c : traj.in_contact) {
    for (bool b : c) m.in_contact().push_back(b);
  }
  for (const auto& f : traj.footholds) {
    spot_gcs_msgs::msg::PlannedFoothold pf;
    pf.leg(std::string(spot_kinematics::LegName(f.leg)));
    pf.touchdown_time(f.touchdown_time);
    pf.contact(point(f.contact));
    pf.stance_index(f.stance_index);
    m.footholds().push_back(pf);
  }
  if (traj.final_feet) {
    for (const auto& p : *traj.final_feet) m.final_feet().push_back(point(p));
  }
  return m;
}

spot_control::JointTrajectory FromMsg(const spot_gcs_msgs::msg::ReferenceTrajectory& m) {
  spot_control::JointTrajectory t;
  const std::size_t n = m.t().size();
  t.t = m.t();
  if (m.q().size() != 12 * n || m.v().size() != 12 * n) bad("/reference: q and v must be 12 x N");
  for (std::size_t k = 0; k < n; ++k) {
    spot_kinematics::Vector12d q, v;
    for (int j = 0; j < 12; ++j) {
      q(j) = m.q()[12 * k + static_cast<std::size_t>(j)];
      v(j) = m.v()[12 * k + static_cast<std::size_t>(j)];
    }
    t.q.push_back(q);
    t.v.push_back(v);
  }
  for (const auto& b : m.base()) t.base.push_back(isometry(b));
  if (!m.contact_force().empty()) {
    if (m.contact_force().size() != 12 * n) bad("/reference: contact_force must be empty or N x 4 x 3");
    for (std::size_t k = 0; k < n; ++k) {
      std::array<Eigen::Vector3d, 4> f;
      for (std::size_t l = 0; l < 4; ++l) {
        for (std::size_t i = 0; i < 3; ++i) f[l](static_cast<int>(i)) = m.contact_force()[12 * k + 3 * l + i];
      }
      t.contact_force.push_back(f);
    }
  }
  if (!m.in_contact().empty()) {
    if (m.in_contact().size() != 4 * n) bad("/reference: in_contact must be empty or N x 4");
    for (std::size_t k = 0; k < n; ++k) {
      t.in_contact.push_back({m.in_contact()[4 * k], m.in_contact()[4 * k + 1],
                              m.in_contact()[4 * k + 2], m.in_contact()[4 * k + 3]});
    }
  }
  for (const auto& f : m.footholds()) {
    spot_control::PlannedFoothold pf;
    pf.leg = spot_kinematics::LegFromName(f.leg());
    pf.touchdown_time = f.touchdown_time();
    pf.contact = vec(f.contact());
    pf.stance_index = f.stance_index();
    t.footholds.push_back(pf);
  }
  if (!m.final_feet().empty()) {
    if (m.final_feet().size() != 4) bad("/reference: final_feet must be empty or 4 points");
    std::array<Eigen::Vector3d, 4> ff;
    for (std::size_t l = 0; l < 4; ++l) ff[l] = vec(m.final_feet()[l]);
    t.final_feet = ff;
  }
  t.validate();
  return t;
}

trajectory_msgs::msg::JointTrajectory ToJointTrajectory(const spot_control::JointTrajectory& traj,
                                                       const spot_kinematics::Model& model) {
  trajectory_msgs::msg::JointTrajectory m;
  m.header().frame_id("world");
  m.joint_names(JointNames(model));
  for (std::size_t k = 0; k < traj.size(); ++k) {
    trajectory_msgs::msg::JointTrajectoryPoint p;
    p.positions(std::vector<double>(traj.q[k].data(), traj.q[k].data() + 12));
    p.velocities(std::vector<double>(traj.v[k].data(), traj.v[k].data() + 12));
    const long long ns = std::llround((traj.t[k] - traj.start_time()) * 1e9);
    p.time_from_start().sec(static_cast<int32_t>(ns / 1000000000LL));
    p.time_from_start().nanosec(static_cast<uint32_t>(ns % 1000000000LL));
    m.points().push_back(p);
  }
  return m;
}

void ToMsgs(const spot_control::SensorData& s, const spot_kinematics::Model& model, SensorMsgs& out) {
  const auto stamp = ToTime(s.time);
  out.joints.header().stamp(stamp);
  out.joints.header().frame_id("body");
  if (out.joints.name().empty()) out.joints.name(JointNames(model));
  out.joints.position(std::vector<double>(s.q.data(), s.q.data() + 12));
  out.joints.velocity(std::vector<double>(s.v.data(), s.v.data() + 12));
  out.joints.effort(std::vector<double>(s.tau.data(), s.tau.data() + 12));
  out.imu.header().stamp(stamp);
  out.imu.header().frame_id("body");
  // No orientation estimate from this IMU: ROS's convention is covariance[0] = -1.
  out.imu.orientation().w(1.0);
  out.imu.orientation_covariance()[0] = -1.0;
  out.imu.angular_velocity().x(s.imu.angular_velocity.x());
  out.imu.angular_velocity().y(s.imu.angular_velocity.y());
  out.imu.angular_velocity().z(s.imu.angular_velocity.z());
  out.imu.linear_acceleration().x(s.imu.linear_acceleration.x());
  out.imu.linear_acceleration().y(s.imu.linear_acceleration.y());
  out.imu.linear_acceleration().z(s.imu.linear_acceleration.z());
  out.contacts.header().stamp(stamp);
  out.contacts.header().frame_id("body");
  if (out.contacts.name().empty()) out.contacts.name(FootNames());
  out.contacts.contact(std::vector<bool>(s.foot_contact.begin(), s.foot_contact.end()));
}

spot_control::SensorData FromMsgs(const sensor_msgs::msg::JointState& js,
                                  const sensor_msgs::msg::Imu& imu,
                                  const spot_gcs_msgs::msg::FootContacts& fc,
                                  const spot_kinematics::Model& model) {
  if (js.name() != JointNames(model)) bad("/joint_states: joint names are not this robot's");
  if (js.position().size() != 12 || js.velocity().size() != 12 || js.effort().size() != 12) {
    bad("/joint_states: position, velocity and effort need 12 entries");
  }
  if (fc.contact().size() != 4) bad("/foot_contacts: contact needs 4 entries");
  const long long t = Nanoseconds(js.header().stamp());
  if (Nanoseconds(imu.header().stamp()) != t || Nanoseconds(fc.header().stamp()) != t) {
    bad("sensor sample: /joint_states, /imu and /foot_contacts stamps differ");
  }
  spot_control::SensorData s;
  s.time = FromTime(js.header().stamp());
  for (int j = 0; j < 12; ++j) {
    const auto J = static_cast<std::size_t>(j);
    s.q(j) = js.position()[J];
    s.v(j) = js.velocity()[J];
    s.tau(j) = js.effort()[J];
  }
  s.imu.angular_velocity = {imu.angular_velocity().x(), imu.angular_velocity().y(), imu.angular_velocity().z()};
  s.imu.linear_acceleration = {imu.linear_acceleration().x(), imu.linear_acceleration().y(),
                               imu.linear_acceleration().z()};
  for (std::size_t l = 0; l < 4; ++l) s.foot_contact[l] = fc.contact()[l];
  return s;
}

void ToMsg(const spot_control::JointCommand& c, double stamp, const spot_kinematics::Model& model,
           spot_gcs_msgs::msg::JointCommand& out) {
  out.header().stamp(ToTime(stamp));
  out.header().frame_id("body");
  if (out.name().empty()) out.name(JointNames(model));
  auto v = [](const spot_kinematics::Vector12d& x) { return std::vector<double>(x.data(), x.data() + 12); };
  out.position(v(c.q));
  out.velocity(v(c.v));
  out.effort(v(c.tau_ff));
  out.k_q_p(v(c.kp));
  out.k_qd_p(v(c.kd));
}

std::optional<spot_control::JointCommand> FromMsg(const spot_gcs_msgs::msg::JointCommand& m,
                                                  const spot_kinematics::Model& model,
                                                  std::string* why) {
  auto reject = [&](const std::string& w) -> std::optional<spot_control::JointCommand> {
    if (why) *why = w;
    return std::nullopt;
  };
  if (m.name() != JointNames(model)) return reject("joint names are not this robot's 12 joints in order");
  const std::array<std::pair<const char*, const std::vector<double>*>, 5> fields = {{
      {"position", &m.position()}, {"velocity", &m.velocity()}, {"effort", &m.effort()},
      {"k_q_p", &m.k_q_p()}, {"k_qd_p", &m.k_qd_p()}}};
  for (const auto& [name, f] : fields) {
    if (f->size() != 12) return reject(std::string(name) + " has " + std::to_string(f->size()) + " entries, expected 12");
    for (std::size_t j = 0; j < 12; ++j) {
      if (!std::isfinite((*f)[j])) return reject(std::string(name) + "[" + std::to_string(j) + "] is not finite");
    }
  }
  spot_control::JointCommand c;
  for (int j = 0; j < 12; ++j) {
    const auto J = static_cast<std::size_t>(j);
    c.q(j) = m.position()[J];
    c.v(j) = m.velocity()[J];
    c.tau_ff(j) = m.effort()[J];
    c.kp(j) = m.k_q_p()[J];
    c.kd(j) = m.k_qd_p()[J];
    if (c.kp(j) < 0 || c.kd(j) < 0) return reject("gain of joint " + std::to_string(j) + " is negative");
  }
  return c;
}

nav_msgs::msg::Odometry ToOdometry(double stamp, const Eigen::Isometry3d& base,
                                   const Eigen::Vector3d& lin, const Eigen::Vector3d& ang,
                                   const std::string& frame, const std::string& child) {
  nav_msgs::msg::Odometry o;
  o.header().stamp(ToTime(stamp));
  o.header().frame_id(frame);
  o.child_frame_id(child);
  o.pose().pose(pose(base));
  // ROS: the twist is in the child frame.
  const Eigen::Matrix3d Rt = base.linear().transpose();
  const Eigen::Vector3d l = Rt * lin, a = Rt * ang;
  o.twist().twist().linear().x(l.x());
  o.twist().twist().linear().y(l.y());
  o.twist().twist().linear().z(l.z());
  o.twist().twist().angular().x(a.x());
  o.twist().twist().angular().y(a.y());
  o.twist().twist().angular().z(a.z());
  return o;
}

spot_gcs_msgs::msg::RunRecord ToRunRecord(const std::string& csv, const std::string& summary_json, double stamp) {
  spot_gcs_msgs::msg::RunRecord m;
  m.header().stamp(ToTime(stamp));
  m.header().frame_id("world");
  std::istringstream in(csv);
  std::string line;
  if (!std::getline(in, line) || line.empty()) throw std::invalid_argument("run record: the log has no header line");
  {
    std::istringstream h(line);
    for (std::string c; std::getline(h, c, ',');) m.columns().push_back(c);
  }
  const std::size_t n = m.columns().size();
  std::vector<double>& v = m.values();
  v.reserve(n * 8192);
  std::uint32_t rows = 0;
  for (std::size_t lineno = 2; std::getline(in, line); ++lineno) {
    if (line.empty()) continue;
    const char* p = line.c_str();
    for (std::size_t k = 0; k < n; ++k) {
      char* end = nullptr;
      const double x = std::strtod(p, &end);
      if (end == p || (*end != ',' && *end != '\0') || (k + 1 < n) != (*end == ',')) {
        throw std::invalid_argument("run record: log line " + std::to_string(lineno) + ", column " +
                                    m.columns()[k] + ": not a number or wrong column count");
      }
      v.push_back(x);
      p = end + (*end == ',' ? 1 : 0);
    }
    ++rows;
  }
  m.rows(rows);
  m.summary_json(summary_json);
  return m;
}

std::string RunRecordCsv(const spot_gcs_msgs::msg::RunRecord& m) {
  const std::size_t n = m.columns().size();
  if (n == 0) throw std::invalid_argument("run record: no columns");
  if (m.values().size() != n * static_cast<std::size_t>(m.rows())) {
    throw std::invalid_argument("run record: " + std::to_string(m.values().size()) + " values for " +
                                std::to_string(m.rows()) + " rows x " + std::to_string(n) + " columns");
  }
  std::string out;
  out.reserve(m.values().size() * 12);
  for (std::size_t k = 0; k < n; ++k) out += (k ? "," : "") + m.columns()[k];
  out += "\n";
  char buf[40];
  for (std::size_t r = 0; r < m.rows(); ++r) {
    for (std::size_t k = 0; k < n; ++k) {
      std::snprintf(buf, sizeof buf, "%s%.9g", k ? "," : "", m.values()[r * n + k]);
      out += buf;
    }
    out += "\n";
  }
  return out;
}

}  // namespace spot_bridge
