#pragma once
/// @file
/// @brief Convex edge costs l_e(x_u, x_v) of a graph of convex sets.

#include <Eigen/Core>

namespace gcs {

/// A convex, nonnegative edge cost, a function of the edge variable z = [x_u; x_v].
///
/// | kind          | value                  | perspective (flow phi, w = phi z)      |
/// |---------------|------------------------|----------------------------------------|
/// | kConstant     | c                      | c phi                                  |
/// | kLinear       | a.z + c                | a.w + c phi                            |
/// | kSquaredNorm  | ||M z + m||^2          | ||M w + m phi||^2 / phi                |
/// | kNorm         | ||M z + m||_2          | ||M w + m phi||_2                      |
///
/// Constant and linear costs keep the relaxation a linear program. Squared and plain norms are
/// handled by an outer approximation with tangent planes of the perspective (each one linear in
/// (w, phi), valid everywhere), so every relaxation value is a certified lower bound.
struct EdgeCost {
  enum class Kind { kConstant, kLinear, kSquaredNorm, kNorm };

  Kind kind = Kind::kConstant;
  double c = 0.0;        ///< constant term (kConstant, kLinear)
  Eigen::VectorXd a;     ///< linear coefficients over z (kLinear)
  Eigen::MatrixXd M;     ///< affine map z -> M z + m (kSquaredNorm, kNorm)
  Eigen::VectorXd m;     ///< offset of the affine map (kSquaredNorm, kNorm)

  /// c >= 0. @throws std::invalid_argument if c < 0 or not finite.
  static EdgeCost Constant(double c);
  /// a.z + c: the caller must make sure it is nonnegative on the edge's feasible set.
  static EdgeCost Linear(Eigen::VectorXd a, double c = 0.0);
  /// ||M z + m||^2 (m defaults to zero).
  static EdgeCost SquaredNorm(Eigen::MatrixXd M, Eigen::VectorXd m = Eigen::VectorXd());
  /// ||M z + m||_2 (m defaults to zero).
  static EdgeCost Norm(Eigen::MatrixXd M, Eigen::VectorXd m = Eigen::VectorXd());

  /// The number of entries of z this cost expects (0 for a constant cost: any size).
  [[nodiscard]] int input_size() const;
  /// The cost at z. @throws std::invalid_argument on a size mismatch.
  [[nodiscard]] double Evaluate(const Eigen::Ref<const Eigen::VectorXd>& z) const;
  /// The gradient at z (zero for constant costs; the zero subgradient at a norm's kink).
  [[nodiscard]] Eigen::VectorXd Gradient(const Eigen::Ref<const Eigen::VectorXd>& z) const;
};

/// A non-convex constraint ||M z + m||_2 >= r on an edge, enforced only in the final non-convex
/// restriction (Ipopt, started from the convex restriction's solution), never in the relaxation
/// (the paper's eq. 6: a minimum distance between two points).
struct MinNormConstraint {
  Eigen::MatrixXd M;
  Eigen::VectorXd m;
  double r = 0.0;
  /// ||M z + m|| - r (>= 0 when satisfied).
  [[nodiscard]] double Margin(const Eigen::Ref<const Eigen::VectorXd>& z) const;
};

}  // namespace gcs
