#include "bounds.h"

#include <algorithm>
#include <cmath>

namespace gcs::internal {

// One pass of bound propagation (feasibility-based bound tightening) over the rows
// sign * M z[offset:] <= sign * rhs. Returns false if a box becomes empty or a row cannot hold.
bool PropagateRows(const Eigen::MatrixXd& M, const Eigen::VectorXd& rhs, int offset, double sign,
                   Eigen::VectorXd* lo, Eigen::VectorXd* hi) {
  for (int i = 0; i < M.rows(); ++i) {
    const double b = sign * rhs(i);
    // min of a.z over the box, and how many entries are unbounded below.
    double minsum = 0.0;
    int inf_count = 0, inf_j = -1;
    for (int j = 0; j < M.cols(); ++j) {
      const double a = sign * M(i, j);
      if (a == 0.0) continue;
      const double m = a > 0 ? a * (*lo)(offset + j) : a * (*hi)(offset + j);
      if (std::isinf(m)) {
        ++inf_count;
        inf_j = j;
      } else {
        minsum += m;
      }
    }
    if (inf_count == 0 && minsum > b + 1e-9 * (1.0 + std::abs(b))) return false;
    if (inf_count > 1) continue;
    for (int j = 0; j < M.cols(); ++j) {
      const double a = sign * M(i, j);
      if (a == 0.0 || (inf_count == 1 && j != inf_j)) continue;
      const double own = a > 0 ? a * (*lo)(offset + j) : a * (*hi)(offset + j);
      const double rest = inf_count == 1 ? minsum : minsum - own;
      const double bound = (b - rest) / a;  // a z_j <= b - rest
      if (a > 0) (*hi)(offset + j) = std::min((*hi)(offset + j), bound);
      else (*lo)(offset + j) = std::max((*lo)(offset + j), bound);
      if ((*lo)(offset + j) > (*hi)(offset + j) + 1e-9) return false;
    }
  }
  return true;
}

bool PropagateSet(const Polytope& set, int offset, Eigen::VectorXd* lo, Eigen::VectorXd* hi) {
  return PropagateRows(set.A(), set.b(), offset, 1.0, lo, hi) &&
         PropagateRows(set.C(), set.d(), offset, 1.0, lo, hi) &&
         PropagateRows(set.C(), set.d(), offset, -1.0, lo, hi);
}

}  // namespace gcs::internal
