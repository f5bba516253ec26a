#pragma once
/// @file
/// Contact and timing constraint sets: friction pyramids (6), CoM ground projection inside the
/// shrunk support polygon (beyond the paper), total time window (1).

#include <array>
#include <vector>

#include <Eigen/Core>

#include "spot_wbc/nlp/element_constraint_set.h"
#include "spot_wbc/step_layout.h"

namespace spot_wbc {

using ContactSchedule = std::vector<std::array<bool, 4>>;  ///< [knot][leg]: foot in contact

/// Group "friction": per contact (knot, foot): +-f_x - mu f_z <= 0, +-f_y - mu f_z <= 0
/// (world axes; flat stones).
class FrictionConeConstraint final : public nlp::ElementConstraintSet<FrictionConeConstraint> {
 public:
  FrictionConeConstraint(const StepLayout& layout, const ContactSchedule& contact, double mu);
  ~FrictionConeConstraint() override;
  template <class T>
  void EvalElement(const nlp::Element& e, const T* x, T* g) const;

 private:
  double mu_;
};

/// Group "support_polygon": per knot, for every edge of the convex polygon (CCW) of the
/// contact points: signed distance of (r_x, r_y) inside the edge >= margin.
class SupportPolygonConstraint final : public nlp::ElementConstraintSet<SupportPolygonConstraint> {
 public:
  /// @param polygons per knot, CCW convex polygon vertices (x-y).
  SupportPolygonConstraint(const StepLayout& layout,
                           const std::vector<std::vector<Eigen::Vector2d>>& polygons,
                           double margin);
  ~SupportPolygonConstraint() override;
  template <class T>
  void EvalElement(const nlp::Element& e, const T* x, T* g) const;

 private:
  std::vector<std::vector<Eigen::Vector2d>> polygons_;
};

/// Group "total_time": lo <= sum h_n <= hi.
class TotalTimeConstraint final : public nlp::ElementConstraintSet<TotalTimeConstraint> {
 public:
  TotalTimeConstraint(const StepLayout& layout, double lo, double hi);
  ~TotalTimeConstraint() override;
  template <class T>
  void EvalElement(const nlp::Element& e, const T* x, T* g) const;
};

/// Convex hull (CCW) of points in x-y, collinear points dropped.
[[nodiscard]] std::vector<Eigen::Vector2d> ConvexHull(std::vector<Eigen::Vector2d> pts);
/// Signed distance of p inside a CCW convex polygon (min over edges; positive inside).
[[nodiscard]] double PolygonMargin(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& p);

// ---------------------------------------------------------------------------------------------

template <class T>
void FrictionConeConstraint::EvalElement(const nlp::Element&, const T* x, T* g) const {
  g[0] = x[0] - x[2] * mu_;
  g[1] = -x[0] - x[2] * mu_;
  g[2] = x[1] - x[2] * mu_;
  g[3] = -x[1] - x[2] * mu_;
}

template <class T>
void SupportPolygonConstraint::EvalElement(const nlp::Element& e, const T* x, T* g) const {
  const auto& poly = polygons_[static_cast<std::size_t>(e.knot)];
  const std::size_t m = poly.size();
  for (std::size_t i = 0; i < m; ++i) {
    const Eigen::Vector2d a = poly[i], b = poly[(i + 1) % m];
    const Eigen::Vector2d d = (b - a).normalized();
    // Inward normal of a CCW polygon: (-d_y, d_x).
    g[i] = (x[0] - a.x()) * (-d.y()) + (x[1] - a.y()) * d.x();
  }
}

template <class T>
void TotalTimeConstraint::EvalElement(const nlp::Element& e, const T* x, T* g) const {
  T s = x[0];
  for (std::size_t i = 1; i < e.vars.size(); ++i) s += x[i];
  g[0] = s;
}

}  // namespace spot_wbc
