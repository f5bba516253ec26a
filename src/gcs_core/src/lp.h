#pragma once
// Internal: a sparse linear program builder and thin adapters to Clp (LP) and Cbc (MILP).
// Nothing here is part of the public API; COIN-OR types stay inside lp.cc.

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace gcs::internal {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// min c'x  s.t.  row_lo <= A x <= row_hi,  col_lo <= x <= col_hi.
struct LinearProgram {
  std::vector<double> col_lo, col_hi, obj;
  std::vector<bool> integer;
  std::vector<double> row_lo, row_hi;
  // Row-major triplets.
  std::vector<int> t_row, t_col;
  std::vector<double> t_val;
  /// Optional (empty or one per column): bounds every feasible x meets anyway, implied by the
  /// rows. The barrier without crossover solves with them as column bounds (Clp's barrier
  /// handles free columns poorly); they also keep the Lagrangian bound of approximate duals
  /// finite (LpSolution::dual_bound), where a free column with a reduced cost of 1e-9 would
  /// make it -inf. The simplex paths leave them out.
  std::vector<double> implied_lo, implied_hi;

  int AddVariable(double lo, double hi, double cost = 0.0, bool is_integer = false) {
    col_lo.push_back(lo);
    col_hi.push_back(hi);
    obj.push_back(cost);
    integer.push_back(is_integer);
    return static_cast<int>(obj.size()) - 1;
  }
  /// Starts a row lo <= (terms added with Add) <= hi. @returns its index.
  int AddRow(double lo, double hi) {
    row_lo.push_back(lo);
    row_hi.push_back(hi);
    return static_cast<int>(row_lo.size()) - 1;
  }
  void Add(int row, int col, double val) {
    if (val == 0.0) return;
    t_row.push_back(row);
    t_col.push_back(col);
    t_val.push_back(val);
  }
  [[nodiscard]] int num_cols() const { return static_cast<int>(obj.size()); }
  [[nodiscard]] int num_rows() const { return static_cast<int>(row_lo.size()); }
};

enum class LpStatus { kOptimal, kInfeasible, kUnbounded, kTimeLimit, kError };

struct LpSolution {
  LpStatus status = LpStatus::kError;
  std::vector<double> x;
  double objective = kInf;
  long nodes = 0;               // MILP only
  double best_bound = -kInf;    // MILP only: proven bound
  bool has_solution = false;    // MILP: an incumbent exists
  std::vector<double> reduced_costs;  // LpSolver at an optimum: per column
  // LpSolver at an optimum: Clp's sum of dual infeasibilities (at a barrier interior point: the
  // objective minus the Lagrangian bound)
  double dual_infeasibility = 0;
  /// LpSolver at an optimum: the Lagrangian (weak duality) bound from the row duals; at an
  /// interior point, where the objective is the primal value, this is the valid lower bound.
  double dual_bound = -kInf;
};

/// A cut: lo <= sum val_i x_{col_i} <= hi.
struct SparseRow {
  std::vector<int> cols;
  std::vector<double> vals;
  double lo = -kInf;
  double hi = kInf;
};

/// An LP held by Clp, re-solvable after adding rows (dual simplex warm start).
class LpSolver {
 public:
  LpSolver();
  ~LpSolver();
  LpSolver(const LpSolver&) = delete;
  LpSolver& operator=(const LpSolver&) = delete;

  void Load(const LinearProgram& lp);
  /// Solves from scratch (with presolve) or, after AddRows, warm-started by the dual simplex.
  LpSolution Solve(double time_limit_s = kInf);
  void AddRows(const std::vector<SparseRow>& rows);
  void SetVerbose(bool verbose);
  /// Solve the first time with Clp's barrier (plus crossover) instead of the dual simplex: much
  /// faster on the large, degenerate relaxations of footstep graphs.
  void SetBarrier(bool barrier);
  /// With the barrier: finish by crossover to a vertex (basic) solution (default). Off: stop at
  /// the barrier's interior point (a third to half of the time on footstep relaxations); a
  /// later Solve after AddRows then starts over with the barrier.
  void SetCrossover(bool crossover);
  [[nodiscard]] int num_rows() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A feasibility LP (zero objective) grown and shrunk at the end, like a stack: columns and rows
/// are appended, Truncate drops the newest ones, and each Solve warm-starts from the last basis.
/// Built for checking the prefixes of a path search, where consecutive checks share most rows.
class IncrementalLp {
 public:
  IncrementalLp();
  ~IncrementalLp();
  IncrementalLp(const IncrementalLp&) = delete;
  IncrementalLp& operator=(const IncrementalLp&) = delete;

  /// Appends n columns with bounds [lo, hi] (zero objective). @returns the first new index.
  int AddColumns(int n, double lo, double hi);
  void AddRows(const std::vector<SparseRow>& rows);
  /// Keeps the first num_rows rows and num_cols columns.
  void Truncate(int num_rows, int num_cols);
  /// kOptimal (feasible), kInfeasible, kTimeLimit or kError.
  LpStatus Solve(double time_limit_s = kInf);
  [[nodiscard]] int num_rows() const;
  [[nodiscard]] int num_cols() const;
  /// The last solution (valid after Solve returned kOptimal).
  [[nodiscard]] std::vector<double> solution() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One-shot LP solve with Clp.
LpSolution SolveLp(const LinearProgram& lp, double time_limit_s = kInf, bool verbose = false);

/// max d . x over the LP's feasible set (its objective ignored) for each direction d (dense,
/// one entry per column): one Clp model, each solve warm-started by the primal simplex from the
/// previous optimum (support functions and bounding boxes of small sets, 3-5x cheaper than
/// separate SolveLp calls). +inf where unbounded; nullopt if the set is empty or Clp fails.
std::optional<std::vector<double>> MaximizeDirections(const LinearProgram& lp,
                                                      const std::vector<std::vector<double>>& directions);

/// MILP with Cbc (integer columns as marked in lp.integer), optional incumbent x0.
LpSolution SolveMilp(const LinearProgram& lp, double time_limit_s, double relative_gap,
                     const std::vector<double>* incumbent, bool verbose);

}  // namespace gcs::internal
