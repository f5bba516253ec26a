#pragma once
/// @file
/// A named block of NLP decision variables with values and bounds (ifopt-style VariableSet).

#include <memory>
#include <string>

#include <Eigen/Core>

namespace spot_wbc::nlp {

/// Variables are stored by the set; the Problem assigns the set's offset in the stacked x.
/// Bounds default to (-inf, inf); a variable with lower == upper is fixed (Ipopt treats it as
/// a parameter).
class VariableSet {
 public:
  using Ptr = std::shared_ptr<VariableSet>;

  /// @throws std::invalid_argument if size < 0.
  VariableSet(std::string name, int size);

  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] int size() const { return static_cast<int>(values_.size()); }
  /// Offset in the problem's x, -1 before Problem::AddVariableSet().
  [[nodiscard]] int offset() const { return offset_; }
  /// Global index of entry i. @throws std::logic_error before the set was added to a problem.
  [[nodiscard]] int index(int i) const;

  [[nodiscard]] const Eigen::VectorXd& values() const { return values_; }
  [[nodiscard]] const Eigen::VectorXd& lower() const { return lower_; }
  [[nodiscard]] const Eigen::VectorXd& upper() const { return upper_; }
  Eigen::VectorXd& mutable_values() { return values_; }

  /// @throws std::invalid_argument if lo > hi or i out of range.
  void SetBounds(int i, double lo, double hi);
  /// Bounds lo = hi = value, and the value.
  void Fix(int i, double value);

 private:
  friend class Problem;
  std::string name_;
  Eigen::VectorXd values_, lower_, upper_;
  int offset_ = -1;
};

}  // namespace spot_wbc::nlp
