#pragma once
/// @file
/// @brief H-polytopes {x : A x <= b, C x = d}: the convex sets of gcs_core.

#include <optional>
#include <utility>

#include <Eigen/Core>

namespace gcs {

/// A convex polyhedron in H-representation, {x in R^n : A x <= b, C x = d}.
///
/// Invariants (checked once, in the constructor): A has n columns and as many rows as b; C has n
/// columns and as many rows as d; every entry is finite; n >= 0. The set may be empty or unbounded;
/// IsEmpty() tells. Copyable and movable.
class Polytope final {
 public:
  /// The whole of R^0 (a zero-dimensional point).
  Polytope() = default;
  /// {x : A x <= b}.
  /// @throws std::invalid_argument on a size mismatch ("expected N, got M") or a non-finite entry.
  Polytope(Eigen::MatrixXd A, Eigen::VectorXd b);
  /// {x : A x <= b, C x = d}.
  /// @throws std::invalid_argument on a size mismatch or a non-finite entry.
  Polytope(Eigen::MatrixXd A, Eigen::VectorXd b, Eigen::MatrixXd C, Eigen::VectorXd d);

  /// The singleton {x}. @throws std::invalid_argument if x has a non-finite entry.
  static Polytope Point(const Eigen::Ref<const Eigen::VectorXd>& x);
  /// The box {lb <= x <= ub}. @throws std::invalid_argument on size mismatch or non-finite bound.
  static Polytope Box(const Eigen::Ref<const Eigen::VectorXd>& lb,
                      const Eigen::Ref<const Eigen::VectorXd>& ub);
  /// The whole space R^n (no constraint).
  static Polytope Unconstrained(int n);
  /// The Cartesian product {(x, y) : x in a, y in b}.
  static Polytope Product(const Polytope& a, const Polytope& b);

  [[nodiscard]] int dim() const { return dim_; }
  [[nodiscard]] const Eigen::MatrixXd& A() const { return A_; }
  [[nodiscard]] const Eigen::VectorXd& b() const { return b_; }
  [[nodiscard]] const Eigen::MatrixXd& C() const { return C_; }
  [[nodiscard]] const Eigen::VectorXd& d() const { return d_; }
  [[nodiscard]] int num_inequalities() const { return static_cast<int>(b_.size()); }
  [[nodiscard]] int num_equalities() const { return static_cast<int>(d_.size()); }

  /// True if A x <= b + tol and |C x - d| <= tol, componentwise.
  /// @throws std::invalid_argument if x.size() != dim().
  [[nodiscard]] bool Contains(const Eigen::Ref<const Eigen::VectorXd>& x, double tol = 1e-9) const;

  /// Some point of the set (the Chebyshev-like centre of the inequalities, found by an LP with Clp),
  /// or nullopt if the set is empty. Unbounded sets give a finite point.
  [[nodiscard]] std::optional<Eigen::VectorXd> FeasiblePoint() const;
  /// True if the set has no point (an LP with Clp).
  [[nodiscard]] bool IsEmpty() const { return !FeasiblePoint().has_value(); }
  /// A point of the set inside the box lo <= x <= hi, or nullopt if there is none. Interval bound
  /// propagation first (it often proves emptiness without an LP), then an LP with the box as
  /// column bounds. Callers that know a box around the set (e.g. bounding boxes of its blocks)
  /// get a much cheaper emptiness test. @throws std::invalid_argument on a size mismatch.
  [[nodiscard]] std::optional<Eigen::VectorXd> FeasiblePointInBox(const Eigen::VectorXd& lo,
                                                                  const Eigen::VectorXd& hi) const;
  /// True if the set has no point in the box lo <= x <= hi: bound propagation, then a pure
  /// feasibility LP (cheaper than FeasiblePointInBox, which also centres the point).
  [[nodiscard]] bool IsEmptyInBox(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) const;

  /// The smallest box {lo <= x <= hi} holding the set (2 dim() LPs with Clp; +-infinity where
  /// the set is unbounded), or nullopt if the set is empty.
  [[nodiscard]] std::optional<std::pair<Eigen::VectorXd, Eigen::VectorXd>> BoundingBox() const;

  /// The same set without the inequalities that touch it nowhere: each row whose largest value
  /// over the set is below its bound by more than tol (1 + |b_i|) is dropped (the others imply
  /// it). Rows that touch the set but are still implied (duplicates, a row through a vertex
  /// only) stay. One warm-started LP per row with Clp. Equalities are kept. An empty set is
  /// returned unchanged.
  [[nodiscard]] Polytope WithoutRedundantRows(double tol = 1e-9) const;

  /// The intersection of this set with another of the same dimension.
  /// @throws std::invalid_argument on a dimension mismatch.
  [[nodiscard]] Polytope Intersect(const Polytope& other) const;

 private:
  void CheckInvariants() const;
  std::optional<Eigen::VectorXd> FeasiblePointImpl(const Eigen::VectorXd* lo, const Eigen::VectorXd* hi) const;

  int dim_ = 0;
  Eigen::MatrixXd A_{0, 0};
  Eigen::VectorXd b_{0};
  Eigen::MatrixXd C_{0, 0};
  Eigen::VectorXd d_{0};
};

}  // namespace gcs
