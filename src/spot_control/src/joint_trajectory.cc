#include "spot_control/joint_trajectory.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace spot_control {
namespace {

void ExpectSize(const char* what, std::size_t got, std::size_t expected, bool optional) {
  if ((optional && got == 0) || got == expected) return;
  throw std::invalid_argument(std::string("JointTrajectory: ") + what + " has " +
                              std::to_string(got) + " entries, expected " +
                              std::to_string(expected) + (optional ? " (or 0)" : ""));
}

}  // namespace

void JointTrajectory::validate() const {
  if (t.empty()) throw std::invalid_argument("JointTrajectory: expected >= 1 knot, got 0");
  const std::size_t n = t.size();
  ExpectSize("q", q.size(), n, false);
  ExpectSize("v", v.size(), n, false);
  ExpectSize("base", base.size(), n, true);
  ExpectSize("contact_force", contact_force.size(), n, true);
  ExpectSize("in_contact", in_contact.size(), n, true);
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(t[i]) || (i > 0 && !(t[i] > t[i - 1]))) {
      throw std::invalid_argument("JointTrajectory: times must be finite and strictly increasing (knot " +
                                  std::to_string(i) + ")");
    }
    if (!q[i].allFinite() || !v[i].allFinite()) {
      throw std::invalid_argument("JointTrajectory: non-finite q or v at knot " + std::to_string(i));
    }
    if (!base.empty() && !base[i].matrix().allFinite()) {
      throw std::invalid_argument("JointTrajectory: non-finite base at knot " + std::to_string(i));
    }
    if (!contact_force.empty()) {
      for (const auto& f : contact_force[i]) {
        if (!f.allFinite()) {
          throw std::invalid_argument("JointTrajectory: non-finite force at knot " + std::to_string(i));
        }
      }
    }
  }
  for (const auto& f : footholds) {
    if (!std::isfinite(f.touchdown_time) || !f.contact.allFinite()) {
      throw std::invalid_argument("JointTrajectory: non-finite foothold");
    }
  }
}

TrajectorySample JointTrajectory::sample(double time) const {
  TrajectorySample s;
  const std::size_t n = t.size();
  std::size_t i0 = 0, i1 = 0;
  double u = 0.0, h = 0.0;
  bool outside = false;
  if (time <= t.front()) {
    outside = time < t.front();
  } else if (time >= t.back()) {
    i0 = i1 = n - 1;
    outside = time > t.back();
  } else {
    i1 = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), time) - t.begin());
    i0 = i1 - 1;
    h = t[i1] - t[i0];
    u = (time - t[i0]) / h;
  }
  if (i0 == i1) {
    s.q = q[i0];
    s.v = outside ? spot_kinematics::Vector12d::Zero() : v[i0];
  } else {
    const double u2 = u * u, u3 = u2 * u;
    const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2,
                 h11 = u3 - u2;
    s.q = h00 * q[i0] + h10 * h * v[i0] + h01 * q[i1] + h11 * h * v[i1];
    s.v = (1 - u) * v[i0] + u * v[i1];
  }
  if (!base.empty()) {
    Eigen::Isometry3d b = Eigen::Isometry3d::Identity();
    const Eigen::Quaterniond r0(base[i0].linear()), r1(base[i1].linear());
    b.linear() = r0.slerp(u, r1).toRotationMatrix();
    b.translation() = (1 - u) * base[i0].translation() + u * base[i1].translation();
    s.base = b;
  }
  if (!contact_force.empty()) {
    std::array<Eigen::Vector3d, 4> f;
    for (std::size_t l = 0; l < 4; ++l) {
      f[l] = (1 - u) * contact_force[i0][l] + u * contact_force[i1][l];
    }
    s.contact_force = f;
  }
  if (!in_contact.empty()) s.in_contact = in_contact[i0];
  return s;
}

}  // namespace spot_control
