#pragma once
/// @file
/// A ConstraintSet made of small "elements", each a templated function of a few variables,
/// with exact first and second derivatives by forward-mode automatic differentiation.
///
/// Derived (CRTP) must provide
///   template <class T> void EvalElement(const Element& e, const T* x, T* g) const;
/// where x holds the element's variables in the order of e.vars and g receives e.rows values.
/// An element declares the local indices its function is nonlinear in (`nonlinear`): the
/// function must be affine in the other variables once those are fixed. Then every non-zero
/// Hessian entry involves a nonlinear variable, and the Hessian is computed with one
/// forward-over-forward pass per nonlinear variable (the rest by symmetry).
///
/// Hessian evaluation, per element (the first that applies):
///  - Derived::kCustomHessian = true: Derived::CustomElementHessian(e, x, lambda, columns)
///    fills the columns itself (used where the element's function decomposes into small
///    per-leg terms, see kinematic_constraints.h);
///  - Derived::kHessianVars = NV > 0 and the element has <= NV variables and
///    <= Derived::kHessianNonlinear = NN nonlinear ones: one evaluation with the fixed-size
///    FixedAd2<NV, NN> (all nonlinear directions at once);
///  - otherwise the dynamic Ad2, one pass per nonlinear variable.

#include <algorithm>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "spot_wbc/autodiff.h"
#include "spot_wbc/nlp/constraint_set.h"

namespace spot_wbc::nlp {

struct Element {
  std::vector<int> vars;       ///< global variable indices (no duplicates)
  std::vector<int> nonlinear;  ///< local indices the function is nonlinear in
  int row = 0;                 ///< first local row of the set
  int rows = 0;
  int knot = -1, leg = -1, kind = 0;  ///< free tags for the derived class
};

template <class Derived>
class ElementConstraintSet : public ConstraintSet {
 public:
  using ConstraintSet::ConstraintSet;

  [[nodiscard]] const std::vector<Element>& elements() const { return elements_; }

  void Evaluate(const double* x, double* g) const override {
    double xl[kMaxElementVars];
    for (const Element& e : elements_) {
      Gather(e, x, xl);
      derived().template EvalElement<double>(e, xl, g + e.row);
    }
  }

  [[nodiscard]] int JacobianNonZeros() const override { return jac_nnz_; }

  void JacobianStructure(int* rows, int* cols) const override {
    int k = 0;
    for (const Element& e : elements_) {
      for (int r = 0; r < e.rows; ++r) {
        for (int v : e.vars) {
          rows[k] = e.row + r;
          cols[k] = v;
          ++k;
        }
      }
    }
  }

  void JacobianValues(const double* x, double* values) const override {
    if constexpr (Derived::kJacobianVars > 0) {
      // Fixed-size gradients when every element fits (see kJacobianVars).
      if (max_vars_ <= Derived::kJacobianVars) {
        FixedJacobian<Derived::kJacobianVars>(x, values);
        return;
      }
    }
    Ad1 xl[kMaxElementVars];
    Ad1 gl[kMaxElementVars];
    int k = 0;
    for (const Element& e : elements_) {
      const int n = static_cast<int>(e.vars.size());
      for (int i = 0; i < n; ++i) xl[i] = Ad1(x[e.vars[static_cast<std::size_t>(i)]], n, i);
      derived().template EvalElement<Ad1>(e, xl, gl);
      for (int r = 0; r < e.rows; ++r) {
        const auto& d = gl[r].derivatives();
        for (int i = 0; i < n; ++i) values[k++] = d.size() == n ? d(i) : 0.0;
      }
    }
  }

  [[nodiscard]] int HessianNonZeros() const override { return hessian_enabled() ? hess_nnz_ : 0; }

  void HessianStructure(int* rows, int* cols) const override {
    if (!hessian_enabled()) return;
    int k = 0;
    for (const Element& e : elements_) {
      ForEachHessianEntry(e, [&](int i, int j) {
        const int a = e.vars[static_cast<std::size_t>(i)], b = e.vars[static_cast<std::size_t>(j)];
        rows[k] = a > b ? a : b;
        cols[k] = a > b ? b : a;
        ++k;
      });
    }
  }

  void HessianValues(const double* x, const double* lambda, double* values) const override {
    if (!hessian_enabled()) return;
    double xl[kMaxElementVars];
    HessianColumns columns;
    int k = 0;
    for (std::size_t ei = 0; ei < elements_.size(); ++ei) {
      const Element& e = elements_[ei];
      if (e.nonlinear.empty()) continue;
      Gather(e, x, xl);
      ElementHessian(e, xl, lambda + e.row, columns);
      for (int p = hess_pair_begin_[ei]; p < hess_pair_begin_[ei + 1]; ++p) {
        const auto& ic = hess_pairs_[static_cast<std::size_t>(p)];
        values[k++] = columns[ic.second][ic.first];
      }
    }
  }

  /// columns[c][i] = d^2 (lambda^T g_e) / dx_{nonlinear[c]} dx_i (local indices).
  using HessianColumns = double[kMaxElementVars][kMaxElementVars];

  /// The Hessian columns of one element's lambda-weighted rows at its local point x.
  /// (Public for the tests of the custom and fixed-size paths.)
  void ElementHessian(const Element& e, const double* x, const double* lambda,
                      HessianColumns& columns) const {
    if constexpr (Derived::kCustomHessian) {
      derived().CustomElementHessian(e, x, lambda, columns);
      return;
    } else {
      if constexpr (Derived::kHessianVars > 0) {
        if (static_cast<int>(e.vars.size()) <= Derived::kHessianVars &&
            static_cast<int>(e.nonlinear.size()) <= Derived::kHessianNonlinear) {
          FixedHessian<Derived::kHessianVars, Derived::kHessianNonlinear>(e, x, lambda, columns);
          return;
        }
      }
      DynamicHessian(e, x, lambda, columns);
    }
  }

  /// The generic one-pass-per-nonlinear-variable nested AutoDiff Hessian (reference for tests).
  void DynamicHessian(const Element& e, const double* x, const double* lambda,
                      HessianColumns& columns) const {
    Ad2 xl[kMaxElementVars];
    Ad2 gl[kMaxElementVars];
    const int n = static_cast<int>(e.vars.size());
    for (std::size_t c = 0; c < e.nonlinear.size(); ++c) {
      const int j = e.nonlinear[c];
      for (int i = 0; i < n; ++i) {
        xl[i].value() = Ad1(x[i], n, i);
        xl[i].derivatives().resize(1);
        xl[i].derivatives()(0) = Ad1(i == j ? 1.0 : 0.0, AdVector::Zero(n));
      }
      derived().template EvalElement<Ad2>(e, xl, gl);
      for (int i = 0; i < n; ++i) columns[c][i] = 0.0;
      for (int r = 0; r < e.rows; ++r) {
        const double l = lambda[r];
        if (gl[r].derivatives().size() == 0) continue;
        const auto& d = gl[r].derivatives()(0).derivatives();
        if (d.size() != n) continue;
        for (int i = 0; i < n; ++i) columns[c][i] += l * d(i);
      }
    }
  }

  // Defaults of the derivative hooks (Derived may shadow them). kJacobianVars = NV > 0:
  // Jacobians with the fixed-size FixedAd1<NV> when every element has <= NV variables.
  static constexpr int kJacobianVars = 0;
  static constexpr bool kCustomHessian = false;
  static constexpr int kHessianVars = 0;
  static constexpr int kHessianNonlinear = 0;
  /// Most rows an element with nonlinear variables may have.
  static constexpr int kMaxHessianRows = 8;

 protected:
  /// Adds an element with rows bounded by lower/upper; returns its index.
  /// @throws std::invalid_argument on too many variables or inconsistent sizes.
  int AddElement(Element e, const std::vector<double>& lower, const std::vector<double>& upper) {
    if (e.vars.empty() || static_cast<int>(e.vars.size()) > kMaxElementVars) {
      throw std::invalid_argument(name() + ": element with " + std::to_string(e.vars.size()) +
                                  " variables, expected 1.." + std::to_string(kMaxElementVars));
    }
    if (lower.size() != upper.size() || lower.empty() ||
        static_cast<int>(lower.size()) > kMaxElementVars) {
      throw std::invalid_argument(name() + ": element bounds of inconsistent size");
    }
    e.rows = static_cast<int>(lower.size());
    max_vars_ = std::max(max_vars_, static_cast<int>(e.vars.size()));
    e.row = rows();
    for (std::size_t r = 0; r < lower.size(); ++r) AddRow(lower[r], upper[r]);
    jac_nnz_ += e.rows * static_cast<int>(e.vars.size());
    if (!e.nonlinear.empty() && e.rows > kMaxHessianRows) {
      throw std::invalid_argument(name() + ": element with nonlinear variables and " +
                                  std::to_string(e.rows) + " rows, expected at most " +
                                  std::to_string(kMaxHessianRows));
    }
    elements_.push_back(std::move(e));
    if (hess_pair_begin_.empty()) hess_pair_begin_.push_back(0);
    ForEachHessianEntryIndexed(elements_.back(), [&](int i, int c) {
      ++hess_nnz_;
      hess_pairs_.emplace_back(i, c);
    });
    hess_pair_begin_.push_back(static_cast<int>(hess_pairs_.size()));
    return static_cast<int>(elements_.size()) - 1;
  }

 private:
  const Derived& derived() const { return static_cast<const Derived&>(*this); }

  template <int NV>
  void FixedJacobian(const double* x, double* values) const {
    using T = FixedAd1<NV>;
    T xl[NV];
    T gl[kMaxElementVars];
    int k = 0;
    for (const Element& e : elements_) {
      const int n = static_cast<int>(e.vars.size());
      for (int i = 0; i < n; ++i) {
        xl[i] = T(x[e.vars[static_cast<std::size_t>(i)]], Eigen::Matrix<double, NV, 1>::Unit(i));
      }
      derived().template EvalElement<T>(e, xl, gl);
      for (int r = 0; r < e.rows; ++r) {
        const auto& d = gl[r].derivatives();
        for (int i = 0; i < n; ++i) values[k++] = d(i);
      }
    }
  }

  template <int NV, int NN>
  void FixedHessian(const Element& e, const double* x, const double* lambda,
                    HessianColumns& columns) const {
    using T = FixedAd2<NV, NN>;
    const int n = static_cast<int>(e.vars.size());
    const int nn = static_cast<int>(e.nonlinear.size());
    T xa[NV];
    T ga[kMaxHessianRows];
    SeedSecondOrder<NV, NN>(x, n, e.nonlinear.data(), nn, xa);
    derived().template EvalElement<T>(e, xa, ga);
    for (int c = 0; c < nn; ++c) {
      for (int i = 0; i < n; ++i) columns[c][i] = 0.0;
      for (int r = 0; r < e.rows; ++r) {
        const double l = lambda[r];
        const auto& d = ga[r].derivatives()(c).derivatives();
        for (int i = 0; i < n; ++i) columns[c][i] += l * d(i);
      }
    }
  }

  static void Gather(const Element& e, const double* x, double* xl) {
    for (std::size_t i = 0; i < e.vars.size(); ++i) xl[i] = x[e.vars[i]];
  }

  /// Unique (i, j) local pairs with j nonlinear: for nonlinear j (position c in e.nonlinear),
  /// every i that is linear, or nonlinear with position >= c.
  template <class F>
  static void ForEachHessianEntryIndexed(const Element& e, F&& f) {
    const int n = static_cast<int>(e.vars.size());
    std::vector<int> pos(static_cast<std::size_t>(n), -1);
    for (std::size_t c = 0; c < e.nonlinear.size(); ++c) {
      pos[static_cast<std::size_t>(e.nonlinear[c])] = static_cast<int>(c);
    }
    for (std::size_t c = 0; c < e.nonlinear.size(); ++c) {
      for (int i = 0; i < n; ++i) {
        const int p = pos[static_cast<std::size_t>(i)];
        if (p < 0 || p >= static_cast<int>(c)) f(i, static_cast<int>(c));
      }
    }
  }
  template <class F>
  static void ForEachHessianEntry(const Element& e, F&& f) {
    ForEachHessianEntryIndexed(e, [&](int i, int c) { f(i, e.nonlinear[static_cast<std::size_t>(c)]); });
  }

  std::vector<Element> elements_;
  /// Per element, its (local row i, nonlinear position c) Hessian entries in structure order:
  /// hess_pairs_[hess_pair_begin_[e] .. hess_pair_begin_[e + 1]).
  std::vector<std::pair<int, int>> hess_pairs_;
  std::vector<int> hess_pair_begin_;
  int jac_nnz_ = 0;
  int hess_nnz_ = 0;
  int max_vars_ = 0;
};

}  // namespace spot_wbc::nlp
