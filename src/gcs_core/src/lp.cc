#include "lp.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#ifdef __GLIBC__
#include <malloc.h>
#endif
#include <string>

#include <CbcModel.hpp>
#include <CbcSolver.hpp>
#include <ClpPresolve.hpp>
#include <ClpSimplex.hpp>
#include <ClpSolve.hpp>
#include <CoinMessageHandler.hpp>
#include <CoinPackedMatrix.hpp>
#include <OsiClpSolverInterface.hpp>

namespace gcs::internal {
namespace {

constexpr int kSmallRows = 3000;

#ifdef __GLIBC__
// Clp allocates and frees its work areas (a few hundred kB) on every solve. With glibc's default
// trim threshold and top pad, each free returns the heap top to the kernel and the next solve
// faults it back in: that was 75 % of the footstep graph's build time (thousands of tiny LPs).
// Keep up to 32 MB of freed heap and grow it 16 MB at a time. Process-wide, set once when the
// library loads; memory actually used is unchanged.
const bool kMallocTuned = [] {
  mallopt(M_TRIM_THRESHOLD, 32 << 20);
  mallopt(M_TOP_PAD, 16 << 20);
  return true;
}();
#endif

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

// Loads lp into a Clp model (objective: lp.obj, or `obj` if given), to be minimized.
void LoadInto(const LinearProgram& lp, ClpSimplex* model, const double* obj = nullptr) {
  const CoinPackedMatrix m = Matrix(lp);
  const auto cl = Bounds(lp.col_lo), cu = Bounds(lp.col_hi);
  const auto rl = Bounds(lp.row_lo), ru = Bounds(lp.row_hi);
  model->loadProblem(m, cl.data(), cu.data(), obj != nullptr ? obj : lp.obj.data(), rl.data(), ru.data());
  model->setOptimizationDirection(1.0);
}

// The model the small LPs are solved on: one per thread (constructing a ClpSimplex builds its
// message tables: a fifth of the footstep graph's build time). Its random generator
// (perturbations) is reseeded for every problem: otherwise it runs on from the last solve and
// the same LP can end at another of its optimal vertices, so a plan depended on the plans made
// before it in the process.
ClpSimplex& SmallModel(bool verbose) {
  thread_local ClpSimplex model;
  model.setRandomSeed(1234567);
  model.setLogLevel(verbose ? 1 : 0);  // logs only: verbose solves the same way
  return model;
}

// Appends sparse rows to a Clp model.
void AppendRows(const std::vector<SparseRow>& rows, ClpSimplex* model) {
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
  model->addRows(static_cast<int>(rows.size()), lo.data(), hi.data(), starts.data(), cols.data(), el.data());
}

// A time limit of `seconds` from now on a Clp model, in CPU and in wall-clock seconds (Clp's
// setMaximumSeconds alone counts CPU time, which on a loaded machine runs slower than the
// wall clock); infinity or NaN: none. At least 1 ms, so a limit already past still stops at
// Clp's first check.
void SetTimeLimit(ClpSimplex* model, double seconds) {
  if (std::isfinite(seconds)) {
    model->setMaximumSeconds(std::max(seconds, 1e-3));
    model->setMaximumWallSeconds(std::max(seconds, 1e-3));
  } else {
    model->setMaximumSeconds(-1.0);
    model->setMaximumWallSeconds(-1.0);
  }
}

// Clp's outcome as an LpStatus.
LpStatus StatusOf(const ClpSimplex& m) {
  if (m.isProvenOptimal()) return LpStatus::kOptimal;
  if (m.status() == 1 || m.isProvenPrimalInfeasible()) return LpStatus::kInfeasible;
  if (m.status() == 2 || m.isProvenDualInfeasible()) return LpStatus::kUnbounded;
  if (m.status() == 3) return LpStatus::kTimeLimit;
  return LpStatus::kError;
}

// Status, and at an optimum the point, value and (with_duals) the reduced costs.
LpSolution SolutionOf(const ClpSimplex& m, bool with_duals) {
  LpSolution sol;
  sol.status = StatusOf(m);
  if (sol.status != LpStatus::kOptimal) return sol;
  const double* x = m.primalColumnSolution();
  sol.x.assign(x, x + m.numberColumns());
  sol.objective = m.objectiveValue();
  sol.has_solution = true;
  if (with_duals) {
    const double* dj = m.dualColumnSolution();
    sol.reduced_costs.assign(dj, dj + m.numberColumns());
    sol.dual_infeasibility = m.sumDualInfeasibilities();
  }
  return sol;
}

}  // namespace

// Weak duality with Clp's row duals y at the solution: for any y, every x in the column bounds
// with A x in the row bounds has c'x >= sum_j min_{x_j in bounds} (c - A'y)_j x_j +
// sum_i min_{s_i in row bounds} y_i s_i. So this is a lower bound of the LP whatever the solver's
// tolerances. The column bounds may be tightened by implied ones (any box holding every feasible
// x keeps the inequality); reduced costs below 1e-9 on a bound still infinite are read as zero.
double LagrangianBound(const ClpSimplex& m, const std::vector<double>& implied_lo,
                       const std::vector<double>& implied_hi) {
  const int nr = m.numberRows(), nc = m.numberColumns();
  const double* y = m.dualRowSolution();
  const double* c = m.objective();
  const double *cl = m.columnLower(), *cu = m.columnUpper();
  const double *rl = m.rowLower(), *ru = m.rowUpper();
  const CoinPackedMatrix* a = m.matrix();  // column-ordered
  const double* el = a->getElements();
  const int* row = a->getIndices();
  const CoinBigIndex* start = a->getVectorStarts();
  const int* len = a->getVectorLengths();
  constexpr double kZero = 1e-9;
  auto term = [&](double coef, double lo, double hi) {
    if (coef > 0) return lo > -1e30 ? coef * lo : (coef < kZero ? 0.0 : -kInf);
    if (coef < 0) return hi < 1e30 ? coef * hi : (coef > -kZero ? 0.0 : -kInf);
    return 0.0;
  };
  const bool implied = static_cast<int>(implied_lo.size()) == nc && static_cast<int>(implied_hi.size()) == nc;
  double bound = 0.0;
  for (int j = 0; j < nc; ++j) {
    double rc = c[j];
    for (CoinBigIndex k = start[j]; k < start[j] + len[j]; ++k) rc -= el[k] * y[row[k]];
    const double lo = implied ? std::max(cl[j], implied_lo[j]) : cl[j];
    const double hi = implied ? std::min(cu[j], implied_hi[j]) : cu[j];
    bound += term(rc, lo, hi);
  }
  for (int i = 0; i < nr; ++i) bound += term(y[i], rl[i], ru[i]);
  return std::isnan(bound) ? -kInf : bound;
}

struct LpSolver::Impl {
  ClpSimplex model;
  bool solved_once = false;
  bool verbose = false;
  bool barrier = false;
  bool crossover = true;
  std::vector<double> implied_lo, implied_hi;  // LinearProgram::implied_lo/hi of the loaded LP
};

LpSolver::LpSolver() : impl_(std::make_unique<Impl>()) { impl_->model.setLogLevel(0); }
LpSolver::~LpSolver() = default;

void LpSolver::SetVerbose(bool verbose) {
  impl_->verbose = verbose;
  impl_->model.setLogLevel(verbose ? 1 : 0);
}

void LpSolver::Load(const LinearProgram& lp) {
  LoadInto(lp, &impl_->model);
  impl_->solved_once = false;
  impl_->implied_lo = lp.implied_lo;
  impl_->implied_hi = lp.implied_hi;
}

void LpSolver::SetBarrier(bool barrier) { impl_->barrier = barrier; }
void LpSolver::SetCrossover(bool crossover) { impl_->crossover = crossover; }

int LpSolver::num_rows() const { return impl_->model.numberRows(); }

void LpSolver::AddRows(const std::vector<SparseRow>& rows) { AppendRows(rows, &impl_->model); }

// The barrier without crossover on Clp's presolved model, postsolved without the clean-up that
// ClpSimplex::initialSolve runs after it: that primal simplex on the full model ("presolved
// model was optimal, full model needs cleaning up") is a crossover in disguise and can stall
// (20 s of degenerate values passes on a 93-vertex footstep graph whose barrier took 0.1 s).
// The postsolved point is an interior point within the barrier's tolerances; its value is
// certified by the Lagrangian bound of its duals, not by optimality of a basis.
// Returns nullopt when the interior route does not apply (presolve proved the LP infeasible
// or unbounded, or the barrier stopped short): the caller solves with crossover.
std::optional<LpSolution> SolveInterior(ClpSimplex& model, const std::vector<double>& implied_lo,
                                        const std::vector<double>& implied_hi, double time_limit_s) {
  // The implied bounds go in as column bounds for the barrier: the LP is the same, and Clp's
  // barrier, which handles free columns poorly, converges where it otherwise stops short
  // (status -1/3 on footstep relaxations, measured). The model's own bounds come back after.
  const int n = model.numberColumns();
  const bool implied = static_cast<int>(implied_lo.size()) == n && static_cast<int>(implied_hi.size()) == n;
  std::vector<double> lo(model.columnLower(), model.columnLower() + n);
  std::vector<double> hi(model.columnUpper(), model.columnUpper() + n);
  auto restore = [&] {
    if (!implied) return;
    for (int j = 0; j < n; ++j) model.setColumnBounds(j, lo[j], hi[j]);
  };
  if (implied)
    for (int j = 0; j < n; ++j)
      model.setColumnBounds(j, std::max(lo[j], ClpBound(implied_lo[j])), std::min(hi[j], ClpBound(implied_hi[j])));
  ClpPresolve pinfo;
  ClpSimplex* small = pinfo.presolvedModel(model, 1e-8, false, 5, true);
  if (small == nullptr) {
    restore();
    return std::nullopt;
  }
  small->setLogLevel(model.logLevel());
  // The remaining time, not model.maximumSeconds(): that is Clp's absolute CPU clock reading,
  // which setMaximumSeconds would add the process's CPU time to once more.
  SetTimeLimit(small, time_limit_s);
  const auto start = std::chrono::steady_clock::now();
  small->barrier(false);
  const int status = small->status();
  // Status 3 is also the barrier's own iteration limit: only a stop at the time counts as one.
  const bool out_of_time =
      status == 3 && std::isfinite(time_limit_s) &&
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >= 0.95 * time_limit_s;
  if (status != 0) {
    delete small;
    restore();
    if (out_of_time) {  // out of time: no time for a second try
      LpSolution sol;
      sol.status = LpStatus::kTimeLimit;
      return sol;
    }
    return std::nullopt;
  }
  pinfo.postsolve(true);
  delete small;
  LpSolution sol;
  sol.status = LpStatus::kOptimal;
  const double* x = model.primalColumnSolution();
  sol.x.assign(x, x + n);
  sol.objective = 0.0;
  for (int j = 0; j < n; ++j) sol.objective += model.objective()[j] * x[j];
  const double* dj = model.dualColumnSolution();
  sol.reduced_costs.assign(dj, dj + n);
  sol.has_solution = true;
  sol.dual_bound = LagrangianBound(model, implied_lo, implied_hi);
  // Dual infeasibility as the Lagrangian sees it: the value lost to the duals' slack.
  sol.dual_infeasibility = std::isfinite(sol.dual_bound) ? std::max(0.0, sol.objective - sol.dual_bound) : 0.0;
  restore();
  return sol;
}

LpSolution LpSolver::Solve(double time_limit_s) {
  ClpSimplex& model = impl_->model;
  const auto start = std::chrono::steady_clock::now();
  SetTimeLimit(&model, time_limit_s);
  const bool interior = impl_->barrier && !impl_->crossover;
  if (interior) {
    impl_->solved_once = false;  // an interior point is no basis to warm-start from
    if (auto sol = SolveInterior(model, impl_->implied_lo, impl_->implied_hi, time_limit_s)) return *sol;
    // The second try gets what is left.
    SetTimeLimit(&model, time_limit_s - std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  // The barrier re-solves from scratch: on the degenerate perspective LPs that beats a dual
  // simplex warm start by orders of magnitude (docs/benchmarks.md).
  if (!impl_->solved_once || impl_->barrier) {
    // After a failed interior solve, the dual simplex: Clp's barrier with crossover aborts
    // ("dual off to infinity") on some LPs where the plain barrier stopped short.
    ClpSolve how;
    how.setSolveType(impl_->barrier && !interior ? ClpSolve::useBarrier : ClpSolve::useDual);
    how.setPresolveType(ClpSolve::presolveOn);
    model.initialSolve(how);
    impl_->solved_once = true;
  } else {
    model.dual(0);  // warm start: rows were added, the basis stays dual feasible
  }
  LpSolution sol = SolutionOf(model, /*with_duals=*/true);
  if (sol.status == LpStatus::kOptimal) sol.dual_bound = LagrangianBound(model, impl_->implied_lo, impl_->implied_hi);
  return sol;
}

struct IncrementalLp::Impl {
  ClpSimplex model;
  bool solved_once = false;
};

IncrementalLp::IncrementalLp() : impl_(std::make_unique<Impl>()) { impl_->model.setLogLevel(0); }
IncrementalLp::~IncrementalLp() = default;

int IncrementalLp::num_rows() const { return impl_->model.numberRows(); }
int IncrementalLp::num_cols() const { return impl_->model.numberColumns(); }

int IncrementalLp::AddColumns(int n, double lo, double hi) {
  const int first = impl_->model.numberColumns();
  if (n <= 0) return first;
  std::vector<double> cl(n, ClpBound(lo)), cu(n, ClpBound(hi)), obj(n, 0.0);
  std::vector<CoinBigIndex> starts(n + 1, 0);
  impl_->model.addColumns(n, cl.data(), cu.data(), obj.data(), starts.data(), nullptr, nullptr);
  return first;
}

void IncrementalLp::AddRows(const std::vector<SparseRow>& rows) { AppendRows(rows, &impl_->model); }

void IncrementalLp::Truncate(int num_rows, int num_cols) {
  ClpSimplex& m = impl_->model;
  if (m.numberRows() > num_rows) {
    std::vector<int> which;
    for (int i = num_rows; i < m.numberRows(); ++i) which.push_back(i);
    m.deleteRows(static_cast<int>(which.size()), which.data());
  }
  if (m.numberColumns() > num_cols) {
    std::vector<int> which;
    for (int j = num_cols; j < m.numberColumns(); ++j) which.push_back(j);
    m.deleteColumns(static_cast<int>(which.size()), which.data());
  }
}

LpStatus IncrementalLp::Solve(double time_limit_s) {
  ClpSimplex& m = impl_->model;
  if (m.numberRows() == 0) return LpStatus::kOptimal;
  SetTimeLimit(&m, time_limit_s);
  // Zero objective: phase 1 of the primal simplex from the last basis. (The dual simplex, natural
  // here since every basis is dual feasible, wrongly reports infeasibility with the free,
  // nonbasic new columns: measured on footstep graphs.)
  m.primal(0);
  LpStatus st = StatusOf(m);
  if (st == LpStatus::kError) {  // numerical trouble: once more from scratch
    m.allSlackBasis(true);
    m.primal(0);
    st = StatusOf(m);
  }
  return st;
}

std::vector<double> IncrementalLp::solution() const {
  const double* x = impl_->model.primalColumnSolution();
  return {x, x + impl_->model.numberColumns()};
}

LpSolution SolveLp(const LinearProgram& lp, double time_limit_s, bool verbose) {
  if (lp.num_rows() <= kSmallRows) {
    // Small LPs come by the thousand (emptiness tests, restrictions, path checks): no presolve
    // (it costs ~8x the solve: 165 vs 20 us on a 40 x 8 LP), the primal simplex from the slack
    // basis, on the thread's SmallModel.
    ClpSimplex& model = SmallModel(verbose);
    LoadInto(lp, &model);
    SetTimeLimit(&model, time_limit_s);
    model.allSlackBasis(true);
    model.primal(0);
    return SolutionOf(model, /*with_duals=*/false);
  }
  LpSolver solver;
  solver.SetVerbose(verbose);
  solver.Load(lp);
  return solver.Solve(time_limit_s);
}

std::optional<std::vector<double>> MaximizeDirections(const LinearProgram& lp,
                                                      const std::vector<std::vector<double>>& directions) {
  ClpSimplex& model = SmallModel(false);
  const std::vector<double> zero(lp.num_cols(), 0.0);
  LoadInto(lp, &model, zero.data());
  model.setOptimizationDirection(-1.0);  // maximize
  SetTimeLimit(&model, kInf);
  model.allSlackBasis(true);
  std::vector<double> out;
  out.reserve(directions.size());
  for (const auto& d : directions) {
    for (int j = 0; j < lp.num_cols(); ++j) model.setObjectiveCoefficient(j, d[j]);
    model.primal(1);  // from the last basis (still primal feasible: only the objective changed)
    const LpStatus st = StatusOf(model);
    if (st == LpStatus::kInfeasible) return std::nullopt;
    if (st == LpStatus::kUnbounded) {
      out.push_back(kInf);
      model.allSlackBasis(true);  // an unbounded ray is no basis to go on from
      continue;
    }
    if (st != LpStatus::kOptimal) return std::nullopt;
    double v = 0.0;
    const double* x = model.primalColumnSolution();
    for (int j = 0; j < lp.num_cols(); ++j) v += d[j] * x[j];
    out.push_back(v);
  }
  return out;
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
  // The LP solves inside Cbc (its first, continuous solve included) stop at the limit too.
  SetTimeLimit(osi.getModelPtr(), time_limit_s);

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
    // Wall-clock seconds (Cbc counts CPU seconds by default: on a loaded machine a 60 s limit
    // ran for 365 s).
    args.push_back("-timeMode");
    args.push_back("elapsed");
    args.push_back("-sec");
    args.push_back(std::to_string(std::max(time_limit_s, 0.01)));
  }
  args.push_back("-ratioGap");
  args.push_back(std::to_string(relative_gap));
  args.push_back("-solve");
  args.push_back("-quit");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  const auto start = std::chrono::steady_clock::now();
  CbcMain1(static_cast<int>(argv.size()), argv.data(), model);
  // Out of time, whatever Cbc says: an LP stopped by its limit must not read as a proof.
  const bool out_of_time =
      std::isfinite(time_limit_s) &&
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >= time_limit_s;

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
  } else if (model.isSecondsLimitReached() || out_of_time) {
    // Before the infeasibility test: stopped by the limit without a solution, Cbc can also
    // say "proven optimal" (a footstep MICP was reported infeasible although it has plans).
    sol.status = LpStatus::kTimeLimit;
  } else if (model.isProvenInfeasible() || (model.isProvenOptimal() && !sol.has_solution)) {
    sol.status = LpStatus::kInfeasible;
  } else if (model.isContinuousUnbounded()) {
    sol.status = LpStatus::kUnbounded;
  } else {
    sol.status = LpStatus::kError;
  }
  return sol;
}

}  // namespace gcs::internal
