#pragma once
/// @file
/// Objective terms: a CostTerm adds its value, gradient and Hessian; QuadraticCost is the
/// diagonal quadratic sum_i w_i (x_{k_i} - r_i)^2 used for the posture, velocity and force
/// regularization.

#include <memory>
#include <string>
#include <vector>

namespace spot_wbc::nlp {

class CostTerm {
 public:
  using Ptr = std::shared_ptr<CostTerm>;
  explicit CostTerm(std::string name) : name_(std::move(name)) {}
  virtual ~CostTerm() = default;
  CostTerm(const CostTerm&) = delete;
  CostTerm& operator=(const CostTerm&) = delete;

  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] virtual double Value(const double* x) const = 0;
  /// Adds the gradient into grad (size = number of problem variables).
  virtual void AddGradient(const double* x, double* grad) const = 0;
  [[nodiscard]] virtual int HessianNonZeros() const = 0;
  virtual void HessianStructure(int* rows, int* cols) const = 0;
  /// Values of sigma * Hess, in the order of HessianStructure().
  virtual void HessianValues(const double* x, double sigma, double* values) const = 0;

 private:
  std::string name_;
};

/// sum_i w_i (x_{k_i} - r_i)^2.
class QuadraticCost final : public CostTerm {
 public:
  using CostTerm::CostTerm;
  /// @throws std::invalid_argument if weight < 0 or index < 0.
  void AddTerm(int index, double weight, double reference);
  [[nodiscard]] int terms() const { return static_cast<int>(index_.size()); }

  [[nodiscard]] double Value(const double* x) const override;
  void AddGradient(const double* x, double* grad) const override;
  [[nodiscard]] int HessianNonZeros() const override { return terms(); }
  void HessianStructure(int* rows, int* cols) const override;
  void HessianValues(const double* x, double sigma, double* values) const override;

 private:
  std::vector<int> index_;
  std::vector<double> weight_, reference_;
};

}  // namespace spot_wbc::nlp
