#pragma once
// Internal: the perspective formulation of the shortest-path problem in a GCS, as a linear program
// (binary or continuous flows), plus tangent-plane cuts for norm costs.

#include <vector>

#include <Eigen/Core>

#include "gcs_core/graph_of_convex_sets.h"
#include "deadline.h"
#include "lp.h"

namespace gcs::internal {

struct PerspectiveProgram {
  LinearProgram lp;
  std::vector<int> phi;  ///< column of phi_e per edge id, -1 if the edge is not in the program
  std::vector<int> y0;   ///< first column of y_e (copy of x_u), -1 if absent
  std::vector<int> z0;   ///< first column of z_e (copy of x_v), -1 if absent
  /// column of the flow through each vertex (sum of phi over its out-edges; defined for the
  /// vertices with two-cycle cuts), -1 if absent
  std::vector<int> through;
  /// Two-cycle cuts held back from `lp` (ProgramOptions::lazy_two_cycle_cuts), to be added
  /// when a solution violates them (LazyRowsViolated).
  std::vector<SparseRow> lazy_rows;
  struct NormTerm {
    EdgeId edge;
    int cost;  ///< index into graph.edge(edge).costs
    int ell;   ///< epigraph column
  };
  std::vector<NormTerm> norm_terms;
};

struct ProgramOptions {
  bool binary = false;                  ///< binary flows (the MIP) instead of [0, 1]
  bool two_cycle_cuts = true;           ///< SolveOptions::two_cycle_cuts
  bool spatial_two_cycle_cuts = false;  ///< SolveOptions::spatial_two_cycle_cuts
  bool drop_redundant_rows = true;      ///< SolveOptions::drop_redundant_rows
  /// Two-cycle cuts go to PerspectiveProgram::lazy_rows instead of the program. They tie the
  /// two opposite edges of every two-cycle together, which fills the barrier's Cholesky factor:
  /// 11x its flops on a 162-vertex footstep graph (measured), where few cuts are ever violated.
  bool lazy_two_cycle_cuts = false;
  /// Past it, no more redundant rows are looked for (one LP each): the rest of the program is
  /// built whole, as without drop_redundant_rows.
  Deadline deadline;
};

/// Builds the program over the edges with active[e] == true. `dropped_rows`, if given, receives
/// the number of edge-constraint rows left out as redundant.
PerspectiveProgram BuildPerspectiveProgram(const GraphOfConvexSets& g, VertexId s, VertexId t,
                                           const std::vector<bool>& active,
                                           const ProgramOptions& options,
                                           int* dropped_rows = nullptr);

/// Which inequality rows of edge e's constraints are implied by its endpoints' bounding boxes
/// (after bound propagation through the constraints' equalities): their largest value
/// over the box is at most their bound. Indexed [constraint][row]. Such rows hold at every point
/// of X_u x X_v that meets the other rows, so their perspective rows can be left out of the
/// program without changing it: the perspective of a nonempty polytope depends only on the set,
/// not on its description. Boxes may be infinite (nothing is dropped along them).
std::vector<std::vector<bool>> RedundantEdgeRows(const GraphOfConvexSets& g, EdgeId e,
                                                 const Eigen::VectorXd& box_lo,
                                                 const Eigen::VectorXd& box_hi);

/// Moves the lazy rows that x violates by more than tol (scaled by 1 + |bound|) out of
/// p->lazy_rows and returns them.
std::vector<SparseRow> TakeViolatedLazyRows(PerspectiveProgram* p, const std::vector<double>& x,
                                            double tol);

/// The edge variable w_e = [y_e; z_e] from a solution vector.
Eigen::VectorXd EdgeVariable(const GraphOfConvexSets& g, const PerspectiveProgram& p, EdgeId e,
                             const std::vector<double>& x);

/// The tangent cut of norm term k at the point z0 of its edge (valid for every flow value).
SparseRow TangentCut(const GraphOfConvexSets& g, const PerspectiveProgram& p, int k,
                     const Eigen::VectorXd& z0);

/// Cuts at the current solution for every norm term whose epigraph value is below the true
/// perspective by more than the tolerance; `gap` gets the total shortfall.
std::vector<SparseRow> ViolatedCuts(const GraphOfConvexSets& g, const PerspectiveProgram& p,
                                    const std::vector<double>& x, double tol, double* gap);

}  // namespace gcs::internal
