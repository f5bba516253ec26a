#pragma once
/// @file
/// The NLP, independent of any solver (ifopt-style Problem):
///
///   min_x  sum_c cost_c(x)
///   s.t.   lower_g <= g(x) <= upper_g   (g stacked from the constraint sets, in insertion order)
///          lower_x <=  x   <= upper_x   (x stacked from the variable sets, in insertion order)

#include <string>
#include <vector>

#include <Eigen/Core>

#include "spot_wbc/nlp/constraint_set.h"
#include "spot_wbc/nlp/cost_term.h"
#include "spot_wbc/nlp/variable_set.h"

namespace spot_wbc::nlp {

/// Largest violation of one group: a constraint set, or the bounds of one variable set.
struct GroupViolation {
  std::string group;     ///< constraint set name, or "bounds:<variable set>"
  double violation = 0;  ///< max over the group's rows of max(lo - g, g - up, 0)
  int row = -1;          ///< local row (or variable index) of the largest violation
};

class Problem {
 public:
  /// Assigns the set's offset. @throws std::invalid_argument on a duplicate name.
  void AddVariableSet(VariableSet::Ptr set);
  void AddConstraintSet(ConstraintSet::Ptr set);
  void AddCost(CostTerm::Ptr cost);

  [[nodiscard]] int NumVariables() const { return num_vars_; }
  [[nodiscard]] int NumConstraints() const { return num_rows_; }
  /// @throws std::out_of_range for an unknown name.
  [[nodiscard]] VariableSet& Variables(const std::string& name) const;
  [[nodiscard]] const std::vector<VariableSet::Ptr>& variable_sets() const { return vars_; }
  [[nodiscard]] const std::vector<ConstraintSet::Ptr>& constraint_sets() const { return cons_; }
  [[nodiscard]] const std::vector<CostTerm::Ptr>& costs() const { return costs_; }
  /// First row of each constraint set in g.
  [[nodiscard]] const std::vector<int>& row_offsets() const { return row_offset_; }

  /// Values of all variable sets, stacked. SetX writes them back.
  [[nodiscard]] Eigen::VectorXd GetX() const;
  void SetX(const Eigen::Ref<const Eigen::VectorXd>& x);
  void GetVariableBounds(double* lower, double* upper) const;
  void GetConstraintBounds(double* lower, double* upper) const;

  [[nodiscard]] double EvaluateCost(const double* x) const;
  void EvaluateCostGradient(const double* x, double* grad) const;
  void EvaluateConstraints(const double* x, double* g) const;
  [[nodiscard]] int JacobianNonZeros() const;
  void JacobianStructure(int* rows, int* cols) const;
  void JacobianValues(const double* x, double* values) const;
  [[nodiscard]] int HessianNonZeros() const;
  void HessianStructure(int* rows, int* cols) const;
  void HessianValues(const double* x, double sigma, const double* lambda, double* values) const;

  /// Per-group violations at x (every group, also those with violation 0).
  [[nodiscard]] std::vector<GroupViolation> Violations(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  /// Largest violation over all groups.
  [[nodiscard]] double MaxViolation(const Eigen::Ref<const Eigen::VectorXd>& x) const;

 private:
  std::vector<VariableSet::Ptr> vars_;
  std::vector<ConstraintSet::Ptr> cons_;
  std::vector<CostTerm::Ptr> costs_;
  std::vector<int> row_offset_;
  int num_vars_ = 0;
  int num_rows_ = 0;
};

}  // namespace spot_wbc::nlp
