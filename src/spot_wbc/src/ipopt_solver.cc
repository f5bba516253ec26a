// The only file that sees Ipopt: a TNLP that translates nlp::Problem calls.
#include "spot_wbc/ipopt_solver.h"

#include <chrono>
#include <stdexcept>

#include <spot_io/cpu_time.h>

#include <IpIpoptApplication.hpp>
#include <IpIpoptData.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

namespace spot_wbc {
namespace {

using Ipopt::Index;
using Ipopt::Number;

/// Adds the CPU time of its scope to a counter.
class CpuTimer {
 public:
  explicit CpuTimer(double& acc) : acc_(acc), t0_(spot_io::ThreadCpuMs()) {}
  ~CpuTimer() { acc_ += spot_io::ThreadCpuMs() - t0_; }
  CpuTimer(const CpuTimer&) = delete;
  CpuTimer& operator=(const CpuTimer&) = delete;

 private:
  double& acc_;
  double t0_;
};

class ProblemTnlp final : public Ipopt::TNLP {
 public:
  ProblemTnlp(nlp::Problem& p, const DualStart* duals) : p_(p), duals_(duals) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = p_.NumVariables();
    m = p_.NumConstraints();
    nnz_jac_g = p_.JacobianNonZeros();
    nnz_h_lag = p_.HessianNonZeros();
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index, Number* x_l, Number* x_u, Index, Number* g_l,
                       Number* g_u) override {
    p_.GetVariableBounds(x_l, x_u);
    p_.GetConstraintBounds(g_l, g_u);
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_L,
                          Number* z_U, Index m, bool init_lambda, Number* lambda) override {
    if (init_x) {
      const Eigen::VectorXd x0 = p_.GetX();
      for (Index i = 0; i < n; ++i) x[i] = x0(i);
    }
    if (init_z || init_lambda) {
      if (duals_ == nullptr || duals_->z_lower.size() != n || duals_->lambda.size() != m) return false;
      if (init_z) {
        for (Index i = 0; i < n; ++i) {
          z_L[i] = duals_->z_lower(i);
          z_U[i] = duals_->z_upper(i);
        }
      }
      if (init_lambda) {
        for (Index i = 0; i < m; ++i) lambda[i] = duals_->lambda(i);
      }
    }
    return true;
  }

  bool eval_f(Index, const Number* x, bool, Number& obj_value) override {
    const CpuTimer t(function_ms_);
    obj_value = p_.EvaluateCost(x);
    return std::isfinite(obj_value);
  }

  bool eval_grad_f(Index, const Number* x, bool, Number* grad_f) override {
    const CpuTimer t(function_ms_);
    p_.EvaluateCostGradient(x, grad_f);
    return true;
  }

  bool eval_g(Index, const Number* x, bool, Index m, Number* g) override {
    const CpuTimer t(function_ms_);
    p_.EvaluateConstraints(x, g);
    for (Index i = 0; i < m; ++i) {
      if (!std::isfinite(g[i])) return false;
    }
    return true;
  }

  bool eval_jac_g(Index, const Number* x, bool, Index, Index, Index* iRow, Index* jCol,
                  Number* values) override {
    const CpuTimer t(jacobian_ms_);
    if (values == nullptr) {
      p_.JacobianStructure(iRow, jCol);
    } else {
      p_.JacobianValues(x, values);
    }
    return true;
  }

  bool eval_h(Index, const Number* x, bool, Number obj_factor, Index, const Number* lambda, bool,
              Index, Index* iRow, Index* jCol, Number* values) override {
    const CpuTimer t(hessian_ms_);
    if (values == nullptr) {
      p_.HessianStructure(iRow, jCol);
    } else {
      p_.HessianValues(x, obj_factor, lambda, values);
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number* z_L,
                         const Number* z_U, Index m, const Number*, const Number* lambda,
                         Number obj_value, const Ipopt::IpoptData* ip_data,
                         Ipopt::IpoptCalculatedQuantities*) override {
    x_ = Eigen::Map<const Eigen::VectorXd>(x, n);
    z_l_ = Eigen::Map<const Eigen::VectorXd>(z_L, n);
    z_u_ = Eigen::Map<const Eigen::VectorXd>(z_U, n);
    lambda_ = Eigen::Map<const Eigen::VectorXd>(lambda, m);
    objective_ = obj_value;
    iterations_ = ip_data != nullptr ? ip_data->iter_count() : 0;
    finalized_ = true;
  }

  nlp::Problem& p_;
  const DualStart* duals_;
  Eigen::VectorXd x_, z_l_, z_u_, lambda_;
  double objective_ = 0.0;
  int iterations_ = 0;
  bool finalized_ = false;
  double function_ms_ = 0.0, jacobian_ms_ = 0.0, hessian_ms_ = 0.0;
};

const char* IpoptStatusName(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
  }
  return "Unknown";
}

}  // namespace

const char* ToString(SolveStatus s) {
  switch (s) {
    case SolveStatus::kSuccess: return "success";
    case SolveStatus::kInfeasible: return "infeasible";
    case SolveStatus::kMaxIterations: return "max_iterations";
    case SolveStatus::kFailed: return "failed";
  }
  return "failed";
}

SolveResult SolveWithIpopt(nlp::Problem& problem, const IpoptOptions& options,
                           const DualStart* duals) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  auto& o = *app->Options();
  o.SetStringValue("linear_solver", "mumps");  // the only solver shipped (BUILD_FACTS 2)
  o.SetIntegerValue("print_level", options.print_level);
  o.SetStringValue("sb", "yes");               // no banner
  o.SetNumericValue("tol", options.tol);
  o.SetNumericValue("constr_viol_tol", options.constr_viol_tol);
  o.SetNumericValue("acceptable_constr_viol_tol", options.constr_viol_tol);
  o.SetIntegerValue("max_iter", options.max_iter);
  o.SetNumericValue("max_cpu_time", options.max_cpu_time);
  o.SetStringValue("mu_strategy", "adaptive");
  o.SetIntegerValue("mumps_mem_percent", options.mumps_mem_percent);
  o.SetIntegerValue("mumps_pivot_order", options.mumps_pivot_order);
  o.SetStringValue("hessian_approximation", options.exact_hessian ? "exact" : "limited-memory");
  if (options.warm_start_duals && duals != nullptr) {
    o.SetStringValue("warm_start_init_point", "yes");
    o.SetNumericValue("warm_start_bound_push", 1e-6);
    o.SetNumericValue("warm_start_mult_bound_push", 1e-6);
  }
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    throw std::runtime_error("Ipopt initialization failed");
  }
  Ipopt::SmartPtr<ProblemTnlp> tnlp =
      new ProblemTnlp(problem, options.warm_start_duals ? duals : nullptr);
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = spot_io::ThreadCpuMs();
  const Ipopt::ApplicationReturnStatus st = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(tnlp)));
  const auto t1 = std::chrono::steady_clock::now();

  SolveResult r;
  r.solve_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  r.solve_cpu_ms = spot_io::ThreadCpuMs() - cpu0;
  r.hessian_cpu_ms = tnlp->hessian_ms_;
  r.jacobian_cpu_ms = tnlp->jacobian_ms_;
  r.function_cpu_ms = tnlp->function_ms_;
  r.ipopt_status = static_cast<int>(st);
  r.ipopt_message = IpoptStatusName(st);
  switch (st) {
    case Ipopt::Solve_Succeeded:
      r.status = SolveStatus::kSuccess;
      break;
    case Ipopt::Infeasible_Problem_Detected:
      r.status = SolveStatus::kInfeasible;
      break;
    case Ipopt::Maximum_Iterations_Exceeded:
    case Ipopt::Maximum_CpuTime_Exceeded:
      r.status = SolveStatus::kMaxIterations;
      break;
    default:
      r.status = SolveStatus::kFailed;
  }
  if (tnlp->finalized_) {
    r.x = tnlp->x_;
    r.lambda = tnlp->lambda_;
    r.z_lower = tnlp->z_l_;
    r.z_upper = tnlp->z_u_;
    r.objective = tnlp->objective_;
    r.iterations = tnlp->iterations_;
  } else {
    r.x = problem.GetX();
  }
  if (IsValid(app->Statistics())) r.iterations = app->Statistics()->IterationCount();
  problem.SetX(r.x);
  r.constraint_violation = problem.MaxViolation(r.x);
  // Solved_To_Acceptable_Level counts as success only if it is feasible to the tolerance.
  if (st == Ipopt::Solved_To_Acceptable_Level && r.constraint_violation <= options.constr_viol_tol) {
    r.status = SolveStatus::kSuccess;
  }
  return r;
}

}  // namespace spot_wbc
