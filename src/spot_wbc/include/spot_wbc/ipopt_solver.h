#pragma once
/// @file
/// Solves an nlp::Problem with Ipopt (TNLP interface, MUMPS). Ipopt stays out of this header
/// (it is linked PRIVATE): only the option and result structs are public.

#include <string>

#include <Eigen/Core>

#include "spot_wbc/nlp/problem.h"

namespace spot_wbc {

struct IpoptOptions {
  int max_iter = 300;             ///< Ipopt max_iter
  double tol = 1e-6;              ///< Ipopt tol (overall NLP error)
  double constr_viol_tol = 1e-7;  ///< Ipopt constr_viol_tol (absolute)
  double max_cpu_time = 30.0;     ///< s, Ipopt max_cpu_time
  bool exact_hessian = true;      ///< false: hessian_approximation limited-memory
  int print_level = 0;            ///< Ipopt print_level (0 silent)
  /// Start from the given multipliers (warm_start_init_point yes); sizes must match.
  bool warm_start_duals = false;
  /// Ipopt mumps_mem_percent: extra MUMPS workspace over its estimate, in %. Ipopt's default
  /// (1000) allocates and clears ~10x the needed memory at every factorization (~25 % of the
  /// solver's own time here); Ipopt enlarges it and refactorizes if it is ever too small.
  int mumps_mem_percent = 10;
  /// Ipopt mumps_pivot_order: 0 = AMD. Ipopt's default (7, automatic choice) costs ~30 % more
  /// factorization time on the step NLP at equal iteration counts (benchmarks_spot_wbc.md).
  int mumps_pivot_order = 0;
};

enum class SolveStatus {
  kSuccess,           ///< Ipopt Solve_Succeeded (or Solved_To_Acceptable_Level, see acceptable)
  kInfeasible,        ///< Ipopt detected local infeasibility
  kMaxIterations,     ///< iteration or CPU-time limit
  kFailed,            ///< restoration failure, error in step computation, other
};

[[nodiscard]] const char* ToString(SolveStatus s);

struct SolveResult {
  SolveStatus status = SolveStatus::kFailed;
  int ipopt_status = 0;         ///< Ipopt::ApplicationReturnStatus value
  std::string ipopt_message;    ///< its name, e.g. "Solve_Succeeded"
  int iterations = 0;
  double solve_ms = 0.0;        ///< wall time of OptimizeTNLP
  double solve_cpu_ms = 0.0;    ///< CPU time (calling thread) of OptimizeTNLP, of which:
  double hessian_cpu_ms = 0.0;  ///< ... in the Lagrangian Hessian callbacks
  double jacobian_cpu_ms = 0.0; ///< ... in the constraint Jacobian callbacks
  double function_cpu_ms = 0.0; ///< ... in the cost, gradient and constraint callbacks
  double objective = 0.0;
  double constraint_violation = 0.0;  ///< max violation of g and variable bounds at x
  Eigen::VectorXd x;            ///< final point (also written back into the problem's sets)
  Eigen::VectorXd lambda, z_lower, z_upper;  ///< multipliers at x
  [[nodiscard]] bool is_success() const { return status == SolveStatus::kSuccess; }
};

/// Warm-start multipliers (used when IpoptOptions::warm_start_duals).
struct DualStart {
  Eigen::VectorXd lambda, z_lower, z_upper;
};

/// Runs Ipopt from the problem's current variable values.
/// @throws std::runtime_error if Ipopt cannot be initialized.
[[nodiscard]] SolveResult SolveWithIpopt(nlp::Problem& problem, const IpoptOptions& options,
                                         const DualStart* duals = nullptr);

}  // namespace spot_wbc
