#pragma once
// Internal: interval bound propagation (feasibility-based bound tightening) over polytope rows.

#include <Eigen/Core>

#include "gcs_core/polytope.h"

namespace gcs::internal {

/// One pass over the rows sign * M z[offset:] <= sign * rhs, tightening the box [lo, hi] of z.
/// Returns false if a box becomes empty or a row cannot hold in the box: a proof that no z in
/// the box satisfies the rows.
bool PropagateRows(const Eigen::MatrixXd& M, const Eigen::VectorXd& rhs, int offset, double sign,
                   Eigen::VectorXd* lo, Eigen::VectorXd* hi);

/// One pass over every row of `set` (on z[offset : offset + set.dim()]).
bool PropagateSet(const Polytope& set, int offset, Eigen::VectorXd* lo, Eigen::VectorXd* hi);

}  // namespace gcs::internal
