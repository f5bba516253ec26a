#include "terrain_io/stone.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "convex_polygon.h"

namespace terrain_io {

Stone::Stone(std::string name, std::vector<Eigen::Vector2d> polygon, double z)
    : name_(std::move(name)), vertices_(std::move(polygon)), z_(z) {
  if (!std::isfinite(z_)) {
    throw std::invalid_argument("Stone '" + name_ + "': z = " + internal::FormatDouble(z_) +
                                " is not finite");
  }
  if (const auto problem = internal::CheckConvexPolygon(vertices_)) {
    throw std::invalid_argument("Stone '" + name_ + "': " + problem->message);
  }
  internal::MakeCounterClockwise(&vertices_);

  const int k = num_vertices();
  A_.resize(k, 2);
  b_.resize(k);
  const Eigen::Vector2d& origin = vertices_[0];
  double twice_area = 0.0;
  Eigen::Vector2d weighted = Eigen::Vector2d::Zero();
  for (int i = 0; i < k; ++i) {
    const Eigen::Vector2d& v = vertices_[i];
    const Eigen::Vector2d& w = vertices_[(i + 1) % k];
    const Eigen::Vector2d d = w - v;
    // Outward normal of a CCW edge: the edge direction turned clockwise.
    const Eigen::Vector2d normal = Eigen::Vector2d(d.y(), -d.x()) / d.norm();
    A_.row(i) = normal.transpose();
    b_(i) = normal.dot(v);
    // Fan triangulation from vertex 0 for area and centroid.
    const Eigen::Vector2d p = v - origin;
    const Eigen::Vector2d q = w - origin;
    const double cross = p.x() * q.y() - p.y() * q.x();
    twice_area += cross;
    weighted += cross * (p + q);
  }
  area_ = 0.5 * twice_area;
  centroid_ = origin + weighted / (3.0 * twice_area);
  // Invariant check in the style of HPolyhedron::CheckInvariants().
  if (!A_.allFinite() || !b_.allFinite() || !centroid_.allFinite()) {
    throw std::invalid_argument("Stone '" + name_ + "': non-finite H-representation");
  }
}

BoundingBox2d Stone::BoundingBox() const {
  BoundingBox2d box;
  box.min = vertices_[0];
  box.max = vertices_[0];
  for (const Eigen::Vector2d& v : vertices_) {
    box.min = box.min.cwiseMin(v);
    box.max = box.max.cwiseMax(v);
  }
  return box;
}

double Stone::MaxViolation(const Eigen::Vector2d& p) const { return (A_ * p - b_).maxCoeff(); }

bool Stone::Contains(const Eigen::Vector2d& p, double tol) const {
  return MaxViolation(p) <= tol;
}

std::optional<Stone> Stone::Shrunk(double margin) const {
  if (!std::isfinite(margin) || margin < 0) {
    throw std::invalid_argument("Stone '" + name_ + "': Shrunk(margin = " +
                                internal::FormatDouble(margin) +
                                ") needs a finite margin >= 0");
  }
  if (margin == 0) return *this;
  std::vector<internal::Halfplane> halfplanes;
  halfplanes.reserve(vertices_.size());
  for (int i = 0; i < num_vertices(); ++i) {
    halfplanes.push_back(internal::Halfplane{A_.row(i).transpose(), b_(i) - margin});
  }
  std::vector<Eigen::Vector2d> shrunk = internal::IntersectHalfplanes(
      halfplanes, vertices_, kMinEdgeLength, kCollinearSin, nullptr);
  if (shrunk.size() < 3 || internal::SignedArea(shrunk) < kMinArea) return std::nullopt;
  return Stone(name_, std::move(shrunk), z_);
}

Stone StoneFromHalfplanes(std::string name, const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                          double z) {
  const std::string who = "StoneFromHalfplanes('" + name + "'): ";
  if (A.cols() != 2 || A.rows() != b.size()) {
    throw std::invalid_argument(who + "expected A of size k x 2 and b of size k, got A " +
                                std::to_string(A.rows()) + " x " + std::to_string(A.cols()) +
                                " and b " + std::to_string(b.size()));
  }
  if (!A.allFinite() || !b.allFinite()) throw std::invalid_argument(who + "non-finite entry");
  std::vector<internal::Halfplane> halfplanes;
  double scale = 1.0;
  for (Eigen::Index i = 0; i < A.rows(); ++i) {
    const Eigen::Vector2d row = A.row(i).transpose();
    const double norm = row.norm();
    if (!(norm > 0)) {
      throw std::invalid_argument(who + "row " + std::to_string(i) + " of A is zero");
    }
    halfplanes.push_back(internal::Halfplane{row / norm, b(i) / norm});
    scale = std::max(scale, std::abs(b(i) / norm));
  }
  // Start from a huge box; if one of its edges survives, the intersection is unbounded.
  const double big = 1e6 * scale;
  const std::vector<Eigen::Vector2d> box{{-big, -big}, {big, -big}, {big, big}, {-big, big}};
  bool unbounded = false;
  std::vector<Eigen::Vector2d> vertices = internal::IntersectHalfplanes(
      halfplanes, box, Stone::kMinEdgeLength, Stone::kCollinearSin, &unbounded);
  if (vertices.size() >= 3 && unbounded) {
    throw std::invalid_argument(who + "the half-planes do not bound a polygon");
  }
  if (vertices.size() < 3 || internal::SignedArea(vertices) < Stone::kMinArea) {
    throw std::invalid_argument(who + "the intersection is empty or has area below " +
                                internal::FormatDouble(Stone::kMinArea));
  }
  return Stone(std::move(name), std::move(vertices), z);
}

}  // namespace terrain_io
