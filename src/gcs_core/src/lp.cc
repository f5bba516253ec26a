#include "lp.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <CbcModel.hpp>
#include <CbcSolver.hpp>
#include <ClpSimplex.hpp>
#include <ClpSolve.hpp>
#include <CoinMessageHandler.hpp>
#include <CoinPackedMatrix.hpp>
#include <OsiClpSolverInterface.hpp>

namespace gcs::internal {
namespace {

double ClpBound(double v) { return std::isinf(v) ? (v > 0 ? COIN_DBL_MAX : -COIN_DBL_MAX) : v; }

std::vector<double> Bounds(const std::vector<double>& v) {
  std::vector<double> out(v.size());
  std::transform(v.begin(), v.end(), out.begin(), ClpBound);
  return out;
}

CoinPackedMatrix Matrix(const LinearProgram& lp) {
  CoinPackedMatrix m(false, lp.t_row.data(), lp.t_col.data(), lp.t_val.data(),
                     static_cast<CoinBigIndex>(lp.t_val.size()));
  // Triplet constructor sizes the matrix by the largest index seen; pad to the declared size.
  m.setDimensions(lp.num_rows(), lp.num_cols());
  return m;
}

}  // namespace

struct LpSolver::Impl {
  ClpSimplex model;
  bool solved_once = false;
  bool verbose = false;
  bool barrier = false;
};

LpSolver::LpSolver() : impl_(std::make_unique<Impl>()) { impl_->model.setLogLevel(0); }
LpSolver::~LpSolver() = default;

void LpSolver::SetVerbose(bool verbose) {
  impl_->verbose = verbose;
  impl_->model.setLogLevel(verbose ? 1 : 0);
}

void LpSolver::Load(const LinearProgram& lp) {
  const CoinPackedMatrix m = Matrix(lp);
  const auto cl = Bounds(lp.col_lo), cu = Bounds(lp.col_hi);
  const auto rl = Bounds(lp.row_lo), ru = Bounds(lp.row_hi);
  impl_->model.loadProblem(m, cl.data(), cu.data(), lp.obj.data(), rl.data(), ru.data());
  impl_->model.setOptimizationDirection(1.0);
  impl_->solved_once = false;
}

void LpSolver::SetBarrier(bool barrier) { impl_->barrier = barrier; }

int LpSolver::num_rows() const { return impl_->model.numberRows(); }

void LpSolver::AddRows(const std::vector<SparseRow>& rows) {
  if (rows.empty()) return;
  std::vector<double> lo, hi, el;
  std::vector<CoinBigIndex> starts{0};
  std::vector<int> cols;
  for (const auto& r : rows) {
    lo.push_back(ClpBound(r.lo));
    hi.push_back(ClpBound(r.hi));
    cols.insert(cols.end(), r.cols.begin(), r.cols.end());
    el.insert(el.end(), r.vals.begin(), r.vals.end());
    starts.push_back(static_cast<CoinBigIndex>(cols.size()));
  }
  impl_->model.addRows(static_cast<int>(rows.size()), lo.data(), hi.data(), starts.data(),
                       cols.data(), el.data());
}

LpSolution LpSolver::Solve(double time_limit_s) {
  ClpSimplex& model = impl_->model;
  if (std::isfinite(time_limit_s)) model.setMaximumSeconds(std::max(time_limit_s, 1e-3));
  // The barrier re-solves from scratch: on the degenerate perspective LPs that beats a dual
  // simplex warm start by orders of magnitude (docs/benchmarks.md).
  if (!impl_->solved_once || impl_->barrier) {
    ClpSolve how;
    how.setSolveType(impl_->barrier ? ClpSolve::useBarrier : ClpSolve::useDual);
    how.setPresolveType(ClpSolve::presolveOn);
    model.initialSolve(how);
    impl_->solved_once = true;
  } else {
    model.dual(0);  // warm start: rows were added, the basis stays dual feasible
  }
  LpSolution sol;
  const int st = model.status();
  if (model.isProvenOptimal()) {
    sol.status = LpStatus::kOptimal;
  } else if (st == 1 || model.isProvenPrimalInfeasible()) {
    sol.status = LpStatus::kInfeasible;
  } else if (st == 2 || model.isProvenDualInfeasible()) {
    sol.status = LpStatus::kUnbounded;
  } else if (st == 3) {
    sol.status = LpStatus::kTimeLimit;
  } else {
    sol.status = LpStatus::kError;
  }
  if (sol.status == LpStatus::kOptimal) {
    const double* x = model.primalColumnSolution();
    sol.x.assign(x, x + model.numberColumns());
    sol.objective = model.objectiveValue();
    sol.has_solution = true;
  }
  return sol;
}

LpSolution SolveLp(const LinearProgram& lp, double time_limit_s, bool verbose) {
  LpSolver solver;
  solver.SetVerbose(verbose);
  solver.Load(lp);
  return solver.Solve(time_limit_s);
}

LpSolution SolveMilp(const LinearProgram& lp, double time_limit_s, double relative_gap,
                     const std::vector<double>* incumbent, bool verbose) {
  OsiClpSolverInterface osi;
  osi.messageHandler()->setLogLevel(verbose ? 1 : 0);
  const CoinPackedMatrix m = Matrix(lp);
  const auto cl = Bounds(lp.col_lo), cu = Bounds(lp.col_hi);
  const auto rl = Bounds(lp.row_lo), ru = Bounds(lp.row_hi);
  osi.loadProblem(m, cl.data(), cu.data(), lp.obj.data(), rl.data(), ru.data());
  for (int j = 0; j < lp.num_cols(); ++j)
    if (lp.integer[j]) osi.setInteger(j);

  CbcModel model(osi);
  CbcMain0(model);  // Cbc's default settings (cuts, heuristics), as its stand-alone solver uses
  model.setLogLevel(verbose ? 1 : 0);
  model.messageHandler()->setLogLevel(verbose ? 1 : 0);
  model.solver()->messageHandler()->setLogLevel(verbose ? 1 : 0);
  if (incumbent != nullptr && static_cast<int>(incumbent->size()) == lp.num_cols()) {
    double obj = 0;
    for (int j = 0; j < lp.num_cols(); ++j) obj += lp.obj[j] * (*incumbent)[j];
    model.setBestSolution(incumbent->data(), lp.num_cols(), obj, true);
  }
  std::vector<std::string> args = {"gcs_core", "-log", verbose ? "1" : "0"};
  if (std::isfinite(time_limit_s)) {
    args.push_back("-sec");
    args.push_back(std::to_string(std::max(time_limit_s, 0.01)));
  }
  args.push_back("-ratioGap");
  args.push_back(std::to_string(relative_gap));
  args.push_back("-solve");
  args.push_back("-quit");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  CbcMain1(static_cast<int>(argv.size()), argv.data(), model);

  LpSolution sol;
  sol.nodes = model.getNodeCount();
  sol.best_bound = model.getBestPossibleObjValue();
  const double* best = model.bestSolution();
  if (best != nullptr) {
    sol.has_solution = true;
    sol.x.assign(best, best + lp.num_cols());
    sol.objective = model.getObjValue();
  }
  if (model.isProvenOptimal() && sol.has_solution) {
    sol.status = LpStatus::kOptimal;
    sol.best_bound = std::min(sol.best_bound, sol.objective);
  } else if (model.isProvenInfeasible() || (model.isProvenOptimal() && !sol.has_solution)) {
    sol.status = LpStatus::kInfeasible;
  } else if (model.isSecondsLimitReached()) {
    sol.status = LpStatus::kTimeLimit;
  } else if (model.isContinuousUnbounded()) {
    sol.status = LpStatus::kUnbounded;
  } else {
    sol.status = LpStatus::kError;
  }
  return sol;
}

}  // namespace gcs::internal
