#pragma once
/// @file
/// A named group of NLP constraints lower <= g(x) <= upper that fills its own rows of the sparse
/// Jacobian and its own entries of the Lagrangian Hessian (ifopt-style ConstraintSet).

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace spot_wbc::nlp {

class ConstraintSet {
 public:
  using Ptr = std::shared_ptr<ConstraintSet>;

  explicit ConstraintSet(std::string name) : name_(std::move(name)) {}
  virtual ~ConstraintSet() = default;
  ConstraintSet(const ConstraintSet&) = delete;
  ConstraintSet& operator=(const ConstraintSet&) = delete;

  /// The constraint group's name, used in violation reports.
  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] int rows() const { return static_cast<int>(lower_.size()); }
  [[nodiscard]] const std::vector<double>& lower() const { return lower_; }
  [[nodiscard]] const std::vector<double>& upper() const { return upper_; }
  /// Whether the set contributes its second derivatives (default true). Set before the
  /// problem is handed to a solver: the Hessian structure depends on it.
  [[nodiscard]] bool hessian_enabled() const { return hessian_enabled_; }
  void set_hessian_enabled(bool on) { hessian_enabled_ = on; }

  /// g(x) into g[0 .. rows()). @param x the problem's full variable vector.
  virtual void Evaluate(const double* x, double* g) const = 0;
  /// Number of structural Jacobian non-zeros; constant for the set's life.
  [[nodiscard]] virtual int JacobianNonZeros() const = 0;
  /// Structure: rows local to the set (0 .. rows()), columns global.
  virtual void JacobianStructure(int* rows, int* cols) const = 0;
  /// Values in the order of JacobianStructure().
  virtual void JacobianValues(const double* x, double* values) const = 0;
  /// Lower-triangle entries (row >= col, global indices) of sum_r lambda_r Hess g_r;
  /// duplicates are allowed (the solver sums them). With the Hessian disabled
  /// (set_hessian_enabled(false)) the set reports no entries: its second derivatives are
  /// left out of the Lagrangian Hessian (a partial, Gauss-Newton-like Hessian); values and
  /// Jacobians stay exact.
  [[nodiscard]] virtual int HessianNonZeros() const = 0;
  virtual void HessianStructure(int* rows, int* cols) const = 0;
  /// @param lambda multipliers of this set's rows (rows() entries).
  virtual void HessianValues(const double* x, const double* lambda, double* values) const = 0;

 protected:
  /// Appends one row with its bounds; returns its local index.
  int AddRow(double lower, double upper) {
    lower_.push_back(lower);
    upper_.push_back(upper);
    return rows() - 1;
  }

 private:
  std::string name_;
  std::vector<double> lower_, upper_;
  bool hessian_enabled_ = true;
};

}  // namespace spot_wbc::nlp
