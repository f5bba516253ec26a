#include "gcs_core/polytope.h"

#include "bounds.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "lp.h"

namespace gcs {
namespace {

void Require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("Polytope: " + what);
}
std::string Expected(const char* what, Eigen::Index expected, Eigen::Index got) {
  return std::string(what) + ": expected " + std::to_string(expected) + ", got " +
         std::to_string(got);
}

}  // namespace

Polytope::Polytope(Eigen::MatrixXd A, Eigen::VectorXd b)
    : Polytope(A, b, Eigen::MatrixXd(0, A.cols()), Eigen::VectorXd(0)) {}

Polytope::Polytope(Eigen::MatrixXd A, Eigen::VectorXd b, Eigen::MatrixXd C, Eigen::VectorXd d)
    : dim_(static_cast<int>(A.cols())),
      A_(std::move(A)),
      b_(std::move(b)),
      C_(std::move(C)),
      d_(std::move(d)) {
  if (C_.rows() == 0 && C_.cols() != dim_) C_.resize(0, dim_);
  if (A_.rows() == 0 && A_.cols() != dim_) A_.resize(0, dim_);
  CheckInvariants();
}

void Polytope::CheckInvariants() const {
  Require(A_.rows() == b_.size(), Expected("rows of A vs size of b", A_.rows(), b_.size()));
  Require(C_.cols() == dim_, Expected("columns of C (the dimension)", dim_, C_.cols()));
  Require(C_.rows() == d_.size(), Expected("rows of C vs size of d", C_.rows(), d_.size()));
  Require(A_.allFinite() && b_.allFinite(), "A and b must be finite (NaN or Inf found)");
  Require(C_.allFinite() && d_.allFinite(), "C and d must be finite (NaN or Inf found)");
}

Polytope Polytope::Point(const Eigen::Ref<const Eigen::VectorXd>& x) {
  const auto n = x.size();
  return Polytope(Eigen::MatrixXd(0, n), Eigen::VectorXd(0), Eigen::MatrixXd::Identity(n, n), x);
}

Polytope Polytope::Box(const Eigen::Ref<const Eigen::VectorXd>& lb,
                       const Eigen::Ref<const Eigen::VectorXd>& ub) {
  Require(lb.size() == ub.size(), Expected("size of ub vs lb", lb.size(), ub.size()));
  const auto n = lb.size();
  Eigen::MatrixXd A(2 * n, n);
  A << Eigen::MatrixXd::Identity(n, n), -Eigen::MatrixXd::Identity(n, n);
  Eigen::VectorXd b(2 * n);
  b << ub, -lb;
  return Polytope(A, b);
}

Polytope Polytope::Unconstrained(int n) {
  Require(n >= 0, "dimension must be >= 0");
  return Polytope(Eigen::MatrixXd(0, n), Eigen::VectorXd(0));
}

Polytope Polytope::Product(const Polytope& a, const Polytope& b) {
  const int n = a.dim() + b.dim();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(a.num_inequalities() + b.num_inequalities(), n);
  A.topLeftCorner(a.num_inequalities(), a.dim()) = a.A();
  A.bottomRightCorner(b.num_inequalities(), b.dim()) = b.A();
  Eigen::VectorXd bb(a.num_inequalities() + b.num_inequalities());
  bb << a.b(), b.b();
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(a.num_equalities() + b.num_equalities(), n);
  C.topLeftCorner(a.num_equalities(), a.dim()) = a.C();
  C.bottomRightCorner(b.num_equalities(), b.dim()) = b.C();
  Eigen::VectorXd d(a.num_equalities() + b.num_equalities());
  d << a.d(), b.d();
  return Polytope(A, bb, C, d);
}

Polytope Polytope::Intersect(const Polytope& other) const {
  Require(other.dim() == dim_, Expected("dimension of the other set", dim_, other.dim()));
  Eigen::MatrixXd A(num_inequalities() + other.num_inequalities(), dim_);
  A << A_, other.A_;
  Eigen::VectorXd b(A.rows());
  b << b_, other.b_;
  Eigen::MatrixXd C(num_equalities() + other.num_equalities(), dim_);
  C << C_, other.C_;
  Eigen::VectorXd d(C.rows());
  d << d_, other.d_;
  return Polytope(A, b, C, d);
}

bool Polytope::Contains(const Eigen::Ref<const Eigen::VectorXd>& x, double tol) const {
  if (x.size() != dim_) throw std::invalid_argument(Expected("Polytope::Contains: size of x", dim_, x.size()));
  if (!x.allFinite()) return false;
  // Row by row, no temporaries: called by the million (witness tests, validation).
  for (int i = 0; i < num_inequalities(); ++i)
    if (A_.row(i).dot(x) - b_(i) > tol) return false;
  for (int i = 0; i < num_equalities(); ++i)
    if (std::abs(C_.row(i).dot(x) - d_(i)) > tol) return false;
  return true;
}

std::optional<Eigen::VectorXd> Polytope::FeasiblePoint() const { return FeasiblePointImpl(nullptr, nullptr); }

namespace {

// Tightens the box [l, h] around the set by bound propagation; false if that proves the set has
// no point in the box.
bool TightenBox(const Polytope& set, Eigen::VectorXd* l, Eigen::VectorXd* h) {
  for (int sweep = 0; sweep < 4; ++sweep)
    if (!internal::PropagateSet(set, 0, l, h)) return false;
  return true;
}

// The set's rows (inequalities, then equalities) over columns 0..dim-1 bounded by lo/hi (free
// where null). With `margin`, a last column r in [0, 1] of cost -1 that every inequality must
// keep as slack, scaled by its row norm: A_i x + r ||A_i|| <= b_i.
internal::LinearProgram SetProgram(const Polytope& set, const Eigen::VectorXd* lo,
                                   const Eigen::VectorXd* hi, bool margin) {
  internal::LinearProgram lp;
  for (int j = 0; j < set.dim(); ++j)
    lp.AddVariable(lo ? (*lo)(j) : -internal::kInf, hi ? (*hi)(j) : internal::kInf);
  const int r = margin ? lp.AddVariable(0.0, 1.0, -1.0) : -1;
  for (int i = 0; i < set.num_inequalities(); ++i) {
    const int row = lp.AddRow(-internal::kInf, set.b()(i));
    for (int j = 0; j < set.dim(); ++j) lp.Add(row, j, set.A()(i, j));
    if (margin) lp.Add(row, r, set.A().row(i).norm());
  }
  for (int i = 0; i < set.num_equalities(); ++i) {
    const int row = lp.AddRow(set.d()(i), set.d()(i));
    for (int j = 0; j < set.dim(); ++j) lp.Add(row, j, set.C()(i, j));
  }
  return lp;
}

}  // namespace

std::optional<Eigen::VectorXd> Polytope::FeasiblePointInBox(const Eigen::VectorXd& lo,
                                                            const Eigen::VectorXd& hi) const {
  if (lo.size() != dim_ || hi.size() != dim_)
    throw std::invalid_argument(Expected("Polytope::FeasiblePointInBox: size of the box", dim_, lo.size()));
  Eigen::VectorXd l = lo, h = hi;
  if (!TightenBox(*this, &l, &h)) return std::nullopt;
  return FeasiblePointImpl(&l, &h);
}

bool Polytope::IsEmptyInBox(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) const {
  if (lo.size() != dim_ || hi.size() != dim_)
    throw std::invalid_argument(Expected("Polytope::IsEmptyInBox: size of the box", dim_, lo.size()));
  Eigen::VectorXd l = lo, h = hi;
  if (!TightenBox(*this, &l, &h)) return true;
  const internal::LinearProgram lp = SetProgram(*this, &l, &h, /*margin=*/false);
  if (lp.num_rows() == 0) return false;
  return internal::SolveLp(lp).status == internal::LpStatus::kInfeasible;
}

std::optional<std::pair<Eigen::VectorXd, Eigen::VectorXd>> Polytope::BoundingBox() const {
  Eigen::VectorXd lo = Eigen::VectorXd::Constant(dim_, -internal::kInf);
  Eigen::VectorXd hi = Eigen::VectorXd::Constant(dim_, internal::kInf);
  if (!TightenBox(*this, &lo, &hi)) return std::nullopt;
  const internal::LinearProgram lp = SetProgram(*this, &lo, &hi, /*margin=*/false);
  if (lp.num_rows() == 0) return std::make_pair(lo, hi);
  std::vector<std::vector<double>> dirs;
  for (int j = 0; j < dim_; ++j)
    for (const double sign : {1.0, -1.0}) {
      dirs.emplace_back(dim_, 0.0);
      dirs.back()[j] = sign;
    }
  const auto v = internal::MaximizeDirections(lp, dirs);
  if (!v) {
    if (IsEmpty()) return std::nullopt;
    return std::make_pair(lo, hi);  // Clp failed: the propagated box is still a valid one
  }
  for (int j = 0; j < dim_; ++j) {
    hi(j) = std::min(hi(j), (*v)[2 * j]);
    lo(j) = std::max(lo(j), -(*v)[2 * j + 1]);
  }
  return std::make_pair(lo, hi);
}

Polytope Polytope::WithoutRedundantRows(double tol) const {
  const int m = num_inequalities();
  if (m <= 1) return *this;
  // A row whose largest value over the set is below its bound touches the set nowhere, so the
  // other rows alone already keep every point inside it (a point beyond it would, by
  // convexity, give a point of the set on it). One model, one warm-started LP per row.
  const internal::LinearProgram lp = SetProgram(*this, nullptr, nullptr, /*margin=*/false);
  std::vector<std::vector<double>> dirs(m);
  for (int i = 0; i < m; ++i) {
    dirs[i].resize(dim_);
    for (int j = 0; j < dim_; ++j) dirs[i][j] = A_(i, j);
  }
  const auto v = internal::MaximizeDirections(lp, dirs);
  if (!v) return *this;  // empty (or Clp failed): nothing to simplify
  std::vector<bool> keep(m, true);
  for (int i = 0; i < m; ++i) keep[i] = !((*v)[i] < b_(i) - tol * (1.0 + std::abs(b_(i))));
  const int kept = static_cast<int>(std::count(keep.begin(), keep.end(), true));
  Eigen::MatrixXd A(kept, dim_);
  Eigen::VectorXd b(kept);
  for (int i = 0, r = 0; i < m; ++i)
    if (keep[i]) {
      A.row(r) = A_.row(i);
      b(r++) = b_(i);
    }
  return Polytope(std::move(A), std::move(b), C_, d_);
}

std::optional<Eigen::VectorXd> Polytope::FeasiblePointImpl(const Eigen::VectorXd* lo, const Eigen::VectorXd* hi) const {
  // max r  s.t.  A_i x + r ||A_i|| <= b_i,  C x = d,  0 <= r <= 1 (r bounded keeps it finite).
  const internal::LinearProgram lp = SetProgram(*this, lo, hi, /*margin=*/true);
  if (lp.num_rows() == 0 && lo == nullptr) return Eigen::VectorXd::Zero(dim_);
  // Allow a point on the boundary: r >= 0 only.
  const auto sol = internal::SolveLp(lp);
  if (sol.status != internal::LpStatus::kOptimal) return std::nullopt;
  Eigen::VectorXd x(dim_);
  for (int j = 0; j < dim_; ++j) x(j) = sol.x[j];
  if (!Contains(x, 1e-7)) return std::nullopt;
  return x;
}

}  // namespace gcs
