#pragma once
/// @file
/// A small convex QP solver on Eigen for the controller's MPC (centroidal_mpc.h): Debian 12 ships
/// no OSQP, qpOASES or HPIPM. The problem is
///
///     minimize   1/2 x' H x + g' x
///     subject to l <= C x <= u          (l_i = -inf or u_i = +inf allowed; l_i = u_i: equality)
///
/// with H dense symmetric positive semidefinite (n x n) and C sparse (m x n). The method is
/// OSQP's ADMM (Stellato et al., Math. Prog. Comp. 2020) on a dense factorization: one
/// Cholesky factor of H + sigma I + C' diag(rho) C per rho, then per iteration one solve with it
/// and one projection onto [l, u]; over-relaxation alpha, adaptive rho (refactored only when rho
/// changes by more than rho_refactor_ratio), and a diagonal equilibration of the problem
/// (variables by 1/sqrt(H_jj), rows of C to unit norm). It is first-order: the solution meets
/// the residual tolerances below, not machine precision. With a strictly convex H it always
/// converges on a feasible problem; infeasibility is not detected (the MPC's problems are feasible
/// by construction: zero tangential force and the minimum normal force satisfy every row).
///
/// Convergence (OSQP's, in the problem's own units, checked every check_interval iterations):
///   ||C x - z||_inf                <= eps_abs + eps_rel max(||C x||_inf, ||z||_inf)
///   ||H x + g + C' y||_inf         <= eps_abs + eps_rel max(||H x||_inf, ||C' y||_inf, ||g||_inf)
/// y are the multipliers of the rows (y_i > 0 at an active upper bound, < 0 at a lower one).

#include <string>

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace spot_control {

struct QpProblem {
  Eigen::MatrixXd H;                   ///< n x n, symmetric PSD (only this is read, not a triangle)
  Eigen::VectorXd g;                   ///< n
  Eigen::SparseMatrix<double> C;       ///< m x n (column-major)
  Eigen::VectorXd l;                   ///< m, may hold -infinity
  Eigen::VectorXd u;                   ///< m, may hold +infinity

  [[nodiscard]] int num_variables() const { return static_cast<int>(g.size()); }
  [[nodiscard]] int num_constraints() const { return static_cast<int>(l.size()); }
  /// 1/2 x' H x + g' x.
  [[nodiscard]] double Objective(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  /// @throws std::invalid_argument "... expected N, got M" on a size mismatch, non-finite H, g
  ///   or C, NaN bounds, or l_i > u_i.
  void Validate() const;
};

struct QpSolverOptions {
  double eps_abs = 1e-3;       ///< absolute residual tolerance (problem units)
  double eps_rel = 1e-4;       ///< relative residual tolerance
  int max_iterations = 4000;   ///< ADMM iterations per Solve
  int check_interval = 5;      ///< iterations between residual checks (and rho updates)
  double rho = 0.1;            ///< initial ADMM penalty (scaled problem)
  double sigma = 1e-6;         ///< regularization of the x-update (keeps the factor definite)
  double alpha = 1.6;          ///< over-relaxation, in (0, 2)
  bool adaptive_rho = true;    ///< OSQP's rule rho *= sqrt(scaled primal / dual residual ratio)
  double rho_refactor_ratio = 5.0;  ///< refactor only if rho changes by more than this factor
  bool scaling = true;         ///< diagonal equilibration (see the file comment)
  /// A warm-started Solve (x0 given) starts from the previous Solve's final rho instead of
  /// `rho` (OSQP's warm start keeps rho too): saves the refactorization the first adaptation
  /// would make.
  bool warm_start_rho = true;
  /// After ADMM converges, OSQP's polish: the rows the iterate has at a bound (scaled z within
  /// -y / rho of it) are taken as the active set, the equality-constrained QP on them is solved
  /// exactly (Schur complement on a Cholesky factor of H), and the result replaces the iterate if
  /// it is primal feasible with multipliers of the right signs (within polish_tolerance) and no
  /// worse in both residuals. Why: the MPC's QP is ill conditioned (the feet's internal forces
  /// are seen only by the force term, eigenvalue 1, the CoM's motion by up to ~1e4), and ADMM
  /// at its tolerances left two solves of the same problem 20 N apart in those directions
  /// (measured); polished, they agree to the solver's precision.
  bool polish = true;
  double polish_tolerance = 1e-6;  ///< primal feasibility and dual sign slack of the polish
};

enum class QpStatus {
  kSolved,         ///< both residuals within tolerance
  kMaxIterations,  ///< not converged within max_iterations (x is the last iterate)
  kNotConvex,      ///< the x-update matrix is not positive definite (H not PSD)
};

[[nodiscard]] std::string QpStatusName(QpStatus status);

struct QpResult {
  QpStatus status = QpStatus::kMaxIterations;
  Eigen::VectorXd x;           ///< primal solution (n)
  Eigen::VectorXd y;           ///< row multipliers (m), sign convention as in the file comment
  double objective = 0.0;      ///< 1/2 x' H x + g' x
  int iterations = 0;
  int factorizations = 0;      ///< Cholesky factorizations (1 + rho refactors)
  double primal_residual = 0.0;  ///< ||C x - z||_inf at the last check
  double dual_residual = 0.0;    ///< ||H x + g + C' y||_inf at the last check
  double rho = 0.0;            ///< final rho (scaled problem)
  bool polished = false;       ///< the polish succeeded (x, y exact on the active set)
  int active_rows = 0;         ///< rows in the polish's active set
  double setup_time = 0.0;     ///< s (wall): scaling and the first factorization
  double solve_time = 0.0;     ///< s (wall): the whole Solve
  [[nodiscard]] bool is_success() const { return status == QpStatus::kSolved; }
};

/// Solves QpProblems; keeps its workspace between calls (no allocation for a problem of the
/// same size as the last, beyond the factorization).
class QpSolver {
 public:
  /// @throws std::invalid_argument if an option is out of range (tolerances < 0, both zero,
  ///   iterations < 1, rho or sigma <= 0, alpha outside (0, 2), rho_refactor_ratio < 1).
  explicit QpSolver(const QpSolverOptions& options = {});

  /// Solves `problem`, started at x0 and y0 (warm start: sizes n and m) or at zero.
  /// @throws std::invalid_argument from QpProblem::Validate() or on a warm start of the wrong size.
  [[nodiscard]] QpResult Solve(const QpProblem& problem, const Eigen::VectorXd* x0 = nullptr,
                               const Eigen::VectorXd* y0 = nullptr);

  [[nodiscard]] const QpSolverOptions& options() const { return options_; }

 private:
  QpSolverOptions options_;
  double last_rho_ = 0.0;  // final rho of the last Solve (0: none yet)
};

}  // namespace spot_control
