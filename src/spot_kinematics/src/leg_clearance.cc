#include "spot_kinematics/leg_clearance.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>
#include <urdf_parser/urdf_parser.h>

#include "spot_io/file.h"

namespace spot_kinematics {
namespace {

/// Signed distance of p to a convex polygon (either orientation) in x-y: positive outside (the
/// Euclidean distance), negative inside (minus the distance to the nearest edge).
double PolygonSignedDistance(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p) {
  const std::size_t n = poly.size();
  if (n == 0) return std::numeric_limits<double>::infinity();
  double area2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& a = poly[i];
    const auto& b = poly[(i + 1) % n];
    area2 += a.x() * b.y() - b.x() * a.y();
  }
  const double orient = area2 >= 0 ? 1.0 : -1.0;
  double max_out = -std::numeric_limits<double>::infinity();  // largest outward edge distance
  double min_seg = std::numeric_limits<double>::infinity();   // distance to the boundary
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d a = poly[i], b = poly[(i + 1) % n];
    const Eigen::Vector2d e = b - a;
    const double len = e.norm();
    if (len <= 0) continue;
    // Outward normal of a CCW polygon's edge is (e.y, -e.x).
    const double out = orient * (e.y() * (p.x() - a.x()) - e.x() * (p.y() - a.y())) / len;
    max_out = std::max(max_out, out);
    const double t = std::clamp((p - a).dot(e) / (len * len), 0.0, 1.0);
    min_seg = std::min(min_seg, (a + t * e - p).norm());
  }
  return max_out <= 0 ? -min_seg : min_seg;
}

/// Distance between the x-y bounding box of a stone and of a segment (a lower bound of the
/// segment's distance to the prism, which has no lower end).
struct Box2 {
  Eigen::Vector2d lo, hi;
};

Box2 StoneBox(const Stone& s) {
  Box2 b{Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()),
         Eigen::Vector2d::Constant(-std::numeric_limits<double>::infinity())};
  for (const auto& v : s.polygon) {
    b.lo = b.lo.cwiseMin(v);
    b.hi = b.hi.cwiseMax(v);
  }
  return b;
}

}  // namespace

double StoneSignedDistance(const Stone& stone, const Eigen::Vector3d& p) {
  const double dh = PolygonSignedDistance(stone.polygon, p.head<2>());
  const double dz = p.z() - stone.z;
  if (dh > 0 && dz > 0) return std::hypot(dh, dz);
  return std::max(dh, dz);  // inside both: minus the smaller depth; else the positive one
}

double CapsuleClearance(const Terrain& terrain, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                        double radius, double cap) {
  double best = cap;
  const Eigen::Vector2d seg_lo = a.head<2>().cwiseMin(b.head<2>());
  const Eigen::Vector2d seg_hi = a.head<2>().cwiseMax(b.head<2>());
  const double seg_zmin = std::min(a.z(), b.z());
  for (const Stone& s : terrain.stones) {
    if (s.polygon.empty()) continue;
    const Box2 box = StoneBox(s);
    const Eigen::Vector2d gap =
        (box.lo - seg_hi).cwiseMax(seg_lo - box.hi).cwiseMax(Eigen::Vector2d::Zero());
    const double gz = std::max(0.0, seg_zmin - s.z);
    // A positive box distance bounds the signed distance from below (an overlap bounds nothing:
    // the segment may be inside the stone).
    const double lb = std::hypot(gap.norm(), gz);
    if (lb > 0 && lb - radius >= best) continue;
    auto f = [&](double t) { return StoneSignedDistance(s, a + t * (b - a)); };
    // Golden-section search of the convex f on [0, 1].
    const double g = 0.5 * (std::sqrt(5.0) - 1.0);
    double lo = 0.0, hi = 1.0;
    double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
    double f1 = f(x1), f2 = f(x2);
    double m = std::min({f(0.0), f(1.0), f1, f2});
    while (hi - lo > 1e-4) {
      if (f1 <= f2) {
        hi = x2;
        x2 = x1;
        f2 = f1;
        x1 = hi - g * (hi - lo);
        f1 = f(x1);
        m = std::min(m, f1);
      } else {
        lo = x1;
        x1 = x2;
        f1 = f2;
        x2 = lo + g * (hi - lo);
        f2 = f(x2);
        m = std::min(m, f2);
      }
    }
    best = std::min(best, m - radius);
  }
  return best;
}

LegClearance ComputeLegClearance(const Model& model, const Data& data, const LegShapes& shapes, Leg leg,
                          const Terrain& terrain, double cap) {
  LegClearance c;
  const auto L = static_cast<std::size_t>(LegIndex(leg));
  double* out[2] = {&c.upper_leg, &c.lower_leg};
  for (std::size_t k = 0; k < 2; ++k) {
    const LinkCapsule& cap_k = shapes.capsules[L][k];
    const Eigen::Isometry3d& T = data.body_pose[static_cast<std::size_t>(cap_k.body)];
    *out[k] = CapsuleClearance(terrain, T * cap_k.a, T * cap_k.b, cap_k.radius, cap);
  }
  const Eigen::Vector3d& foot = data.foot_position[L];
  c.foot = CapsuleClearance(terrain, foot, foot, model.foot_radius, cap);
  return c;
}

LegShapes ParseLegShapes(const Model& model, const std::string& urdf_xml) {
  urdf::ModelInterfaceSharedPtr urdf;
  try {
    urdf = urdf::parseURDF(urdf_xml);
  } catch (const std::exception& e) {
    throw UrdfError(std::string("URDF parse error: ") + e.what());
  }
  if (!urdf) throw UrdfError("URDF parse error: invalid XML");
  LegShapes shapes;
  for (Leg leg : kAllLegs) {
    const auto L = static_cast<std::size_t>(LegIndex(leg));
    for (std::size_t k = 0; k < 2; ++k) {
      const int body = model.leg(leg).bodies[k + 1];  // upper leg, lower leg
      const std::string& name = model.bodies[static_cast<std::size_t>(body)].name;
      auto link = urdf->getLink(name);
      if (!link) throw UrdfError("URDF is missing link '" + name + "'");
      int found = 0;
      for (const auto& col : link->collision_array) {
        if (!col || !col->geometry || col->geometry->type != urdf::Geometry::CYLINDER) continue;
        const auto cyl = std::static_pointer_cast<urdf::Cylinder>(col->geometry);
        const urdf::Pose& o = col->origin;
        const Eigen::Quaterniond q(o.rotation.w, o.rotation.x, o.rotation.y, o.rotation.z);
        const Eigen::Vector3d c(o.position.x, o.position.y, o.position.z);
        const Eigen::Vector3d axis = q.normalized() * Eigen::Vector3d::UnitZ();
        LinkCapsule& cap = shapes.capsules[L][k];
        cap.body = body;
        cap.a = c + 0.5 * cyl->length * axis;
        cap.b = c - 0.5 * cyl->length * axis;
        cap.radius = cyl->radius;
        ++found;
      }
      if (found != 1 || !(shapes.capsules[L][k].radius > 0)) {
        throw UrdfError("link '" + name + "' needs exactly one <collision> cylinder (found " +
                        std::to_string(found) + ")");
      }
    }
  }
  return shapes;
}

LegShapes LoadLegShapes(const Model& model, const std::string& path) {
  std::string text;
  try {
    text = spot_io::ReadFile(path, "URDF file", std::size_t{16} << 20);
  } catch (const spot_io::IoError& e) {
    throw UrdfError(e.what());
  }
  return ParseLegShapes(model, text);
}

LegShapes LoadDefaultLegShapes(const Model& model) { return LoadLegShapes(model, DefaultUrdfPath()); }

}  // namespace spot_kinematics
