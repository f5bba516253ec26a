// VariableSet, QuadraticCost and Problem.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "spot_wbc/nlp/cost_term.h"
#include "spot_wbc/nlp/problem.h"
#include "spot_wbc/nlp/variable_set.h"
#include "infinity.h"

namespace spot_wbc::nlp {

namespace {
using internal::kInf;
}

VariableSet::VariableSet(std::string name, int size) : name_(std::move(name)) {
  if (size < 0) throw std::invalid_argument("VariableSet " + name_ + ": negative size");
  values_ = Eigen::VectorXd::Zero(size);
  lower_ = Eigen::VectorXd::Constant(size, -kInf);
  upper_ = Eigen::VectorXd::Constant(size, kInf);
}

int VariableSet::index(int i) const {
  if (offset_ < 0) throw std::logic_error("VariableSet " + name_ + " is not in a problem");
  if (i < 0 || i >= size()) {
    throw std::out_of_range("VariableSet " + name_ + ": index " + std::to_string(i) +
                            " outside 0.." + std::to_string(size() - 1));
  }
  return offset_ + i;
}

void VariableSet::SetBounds(int i, double lo, double hi) {
  if (i < 0 || i >= size()) throw std::invalid_argument("VariableSet " + name_ + ": bad index");
  if (!(lo <= hi)) {
    throw std::invalid_argument("VariableSet " + name_ + ": lower bound " + std::to_string(lo) +
                                " > upper " + std::to_string(hi) + " at " + std::to_string(i));
  }
  lower_(i) = lo;
  upper_(i) = hi;
}

void VariableSet::Fix(int i, double value) {
  SetBounds(i, value, value);
  values_(i) = value;
}

void QuadraticCost::AddTerm(int index, double weight, double reference) {
  if (index < 0 || !(weight >= 0.0) || !std::isfinite(reference)) {
    throw std::invalid_argument("QuadraticCost " + name() + ": invalid term");
  }
  index_.push_back(index);
  weight_.push_back(weight);
  reference_.push_back(reference);
}

double QuadraticCost::Value(const double* x) const {
  double s = 0.0;
  for (std::size_t i = 0; i < index_.size(); ++i) {
    const double d = x[index_[i]] - reference_[i];
    s += weight_[i] * d * d;
  }
  return s;
}

void QuadraticCost::AddGradient(const double* x, double* grad) const {
  for (std::size_t i = 0; i < index_.size(); ++i) {
    grad[index_[i]] += 2.0 * weight_[i] * (x[index_[i]] - reference_[i]);
  }
}

void QuadraticCost::HessianStructure(int* rows, int* cols) const {
  for (std::size_t i = 0; i < index_.size(); ++i) rows[i] = cols[i] = index_[i];
}

void QuadraticCost::HessianValues(const double*, double sigma, double* values) const {
  for (std::size_t i = 0; i < index_.size(); ++i) values[i] = 2.0 * sigma * weight_[i];
}

void Problem::AddVariableSet(VariableSet::Ptr set) {
  for (const auto& v : vars_) {
    if (v->name() == set->name()) throw std::invalid_argument("duplicate variable set " + set->name());
  }
  set->offset_ = num_vars_;
  num_vars_ += set->size();
  vars_.push_back(std::move(set));
}

void Problem::AddConstraintSet(ConstraintSet::Ptr set) {
  row_offset_.push_back(num_rows_);
  num_rows_ += set->rows();
  cons_.push_back(std::move(set));
}

void Problem::AddCost(CostTerm::Ptr cost) { costs_.push_back(std::move(cost)); }

VariableSet& Problem::Variables(const std::string& name) const {
  for (const auto& v : vars_) {
    if (v->name() == name) return *v;
  }
  throw std::out_of_range("no variable set " + name);
}

Eigen::VectorXd Problem::GetX() const {
  Eigen::VectorXd x(num_vars_);
  for (const auto& v : vars_) x.segment(v->offset(), v->size()) = v->values();
  return x;
}

void Problem::SetX(const Eigen::Ref<const Eigen::VectorXd>& x) {
  if (x.size() != num_vars_) {
    throw std::invalid_argument("Problem::SetX: expected " + std::to_string(num_vars_) +
                                " values, got " + std::to_string(x.size()));
  }
  for (const auto& v : vars_) v->values_ = x.segment(v->offset(), v->size());
}

void Problem::GetVariableBounds(double* lower, double* upper) const {
  for (const auto& v : vars_) {
    for (int i = 0; i < v->size(); ++i) {
      lower[v->offset() + i] = v->lower()(i);
      upper[v->offset() + i] = v->upper()(i);
    }
  }
}

void Problem::GetConstraintBounds(double* lower, double* upper) const {
  for (std::size_t c = 0; c < cons_.size(); ++c) {
    const auto& lo = cons_[c]->lower();
    const auto& up = cons_[c]->upper();
    std::copy(lo.begin(), lo.end(), lower + row_offset_[c]);
    std::copy(up.begin(), up.end(), upper + row_offset_[c]);
  }
}

double Problem::EvaluateCost(const double* x) const {
  double s = 0.0;
  for (const auto& c : costs_) s += c->Value(x);
  return s;
}

void Problem::EvaluateCostGradient(const double* x, double* grad) const {
  std::fill(grad, grad + num_vars_, 0.0);
  for (const auto& c : costs_) c->AddGradient(x, grad);
}

void Problem::EvaluateConstraints(const double* x, double* g) const {
  for (std::size_t c = 0; c < cons_.size(); ++c) cons_[c]->Evaluate(x, g + row_offset_[c]);
}

int Problem::JacobianNonZeros() const {
  int n = 0;
  for (const auto& c : cons_) n += c->JacobianNonZeros();
  return n;
}

void Problem::JacobianStructure(int* rows, int* cols) const {
  int k = 0;
  for (std::size_t c = 0; c < cons_.size(); ++c) {
    const int nnz = cons_[c]->JacobianNonZeros();
    cons_[c]->JacobianStructure(rows + k, cols + k);
    for (int i = 0; i < nnz; ++i) rows[k + i] += row_offset_[c];
    k += nnz;
  }
}

void Problem::JacobianValues(const double* x, double* values) const {
  int k = 0;
  for (const auto& c : cons_) {
    c->JacobianValues(x, values + k);
    k += c->JacobianNonZeros();
  }
}

int Problem::HessianNonZeros() const {
  int n = 0;
  for (const auto& c : costs_) n += c->HessianNonZeros();
  for (const auto& c : cons_) n += c->HessianNonZeros();
  return n;
}

void Problem::HessianStructure(int* rows, int* cols) const {
  int k = 0;
  for (const auto& c : costs_) {
    c->HessianStructure(rows + k, cols + k);
    k += c->HessianNonZeros();
  }
  for (const auto& c : cons_) {
    c->HessianStructure(rows + k, cols + k);
    k += c->HessianNonZeros();
  }
}

void Problem::HessianValues(const double* x, double sigma, const double* lambda,
                            double* values) const {
  int k = 0;
  for (const auto& c : costs_) {
    c->HessianValues(x, sigma, values + k);
    k += c->HessianNonZeros();
  }
  for (std::size_t c = 0; c < cons_.size(); ++c) {
    cons_[c]->HessianValues(x, lambda + row_offset_[c], values + k);
    k += cons_[c]->HessianNonZeros();
  }
}

std::vector<GroupViolation> Problem::Violations(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  std::vector<GroupViolation> out;
  Eigen::VectorXd g(num_rows_);
  EvaluateConstraints(x.data(), g.data());
  for (std::size_t c = 0; c < cons_.size(); ++c) {
    GroupViolation gv{cons_[c]->name(), 0.0, -1};
    for (int r = 0; r < cons_[c]->rows(); ++r) {
      const double val = g(row_offset_[c] + r);
      const double v = std::max({cons_[c]->lower()[static_cast<std::size_t>(r)] - val,
                                 val - cons_[c]->upper()[static_cast<std::size_t>(r)], 0.0});
      if (!std::isfinite(val) || v > gv.violation) {
        gv.violation = std::isfinite(val) ? v : kInf;
        gv.row = r;
      }
    }
    // Several sets may share a group name: merge.
    auto it = std::find_if(out.begin(), out.end(), [&](const GroupViolation& o) { return o.group == gv.group; });
    if (it == out.end()) {
      out.push_back(gv);
    } else if (gv.violation > it->violation) {
      *it = gv;
    }
  }
  for (const auto& v : vars_) {
    GroupViolation gv{"bounds:" + v->name(), 0.0, -1};
    for (int i = 0; i < v->size(); ++i) {
      const double val = x(v->offset() + i);
      const double d = std::max({v->lower()(i) - val, val - v->upper()(i), 0.0});
      if (d > gv.violation) {
        gv.violation = d;
        gv.row = i;
      }
    }
    out.push_back(gv);
  }
  return out;
}

double Problem::MaxViolation(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  double m = 0.0;
  for (const auto& g : Violations(x)) m = std::max(m, g.violation);
  return m;
}

}  // namespace spot_wbc::nlp
