#pragma once
// Internal: backward reachability boxes, a point-dependent admissible heuristic for the search.
//
// The combinatorial distance h(v) (BoundDistances) only knows which edges exist. On graphs whose
// sets are chained by their edge constraints it can be far too optimistic: a point at the back of
// X_v may need more edges to the target than a point at its front (a foot on a stone must land
// near the front edge of the previous stone to make a long step). For integer cost levels k
// (edge weight w_e = floor(lower bound / unit)), let
//   R_k(v) = { x in X_v : some path from (v, x) reaches t with sum of weights <= k }.
// R_0(t) = X_t, and R_k(v) is the union over the edges e = (v, w) of the x_v-projection of
// {(x_v, x_w) in X_v x X_w : (x_v, x_w) in every constraint of e, x_w in R_{k - w_e}(w)}.
// ReachBoxes keeps an axis-aligned box B_k(v) that contains R_k(v): projections are
// over-approximated by interval bound propagation and unions by box hulls, so every box is a
// superset and
//   cost of any path from (v, x) >= unit * min { k : x in B_k(v) }
// is a valid lower bound for every x. Evaluated on a box Q that contains a prefix's feasible
// head points, min { k : B_k(v) meets Q } bounds every completion of the prefix. Boxes only grow
// with k, so each vertex keeps the list of levels at which its box grew; the work is
// proportional to the growth, and it stops at a fixpoint (no box grows for max-weight levels).

#include <utility>
#include <vector>

#include <Eigen/Core>

#include "gcs_core/graph_of_convex_sets.h"
#include "deadline.h"

namespace gcs::internal {

class ReachBoxes {
 public:
  /// Builds the boxes for levels 0..max_level over the active edges. `lower_bounds` from
  /// EdgeCostLowerBounds (finite; negative ones count as 0). unit > 0 is the cost of one level:
  /// an edge of cost lower bound c has weight floor(c / unit + 1e-9). Each R_k(v) is covered by
  /// a union of at most max_boxes boxes (the closest two are hulled when there would be more):
  /// one box loses the "or" between edges that constrain different coordinates (move the left
  /// foot next, or the right one), a few keep it. Past the deadline every vertex gets its whole
  /// set box at the level being built (a superset of R_k, so the bounds stay valid, only weaker)
  /// and the construction ends there.
  ReachBoxes(const GraphOfConvexSets& g, VertexId t, const std::vector<bool>& active,
             const std::vector<double>& lower_bounds, double unit, int max_level,
             int max_boxes = 6, const Deadline& deadline = Deadline());

  /// Cost lower bound (unit * level) of every path to t from a point of X_v in [lo, hi]: +inf if
  /// no box meets it at the fixpoint, unit * (max_level + 1) if none meets it up to max_level.
  [[nodiscard]] double Bound(VertexId v, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) const;

  /// Bound() over the bounding box of X_v.
  [[nodiscard]] double VertexBound(VertexId v) const;

  [[nodiscard]] int levels() const { return levels_; }          ///< levels computed (0..levels-1)
  [[nodiscard]] bool fixpoint() const { return fixpoint_; }     ///< every later level is the same
  [[nodiscard]] long long propagations() const { return propagations_; }
  [[nodiscard]] bool timed_out() const { return timed_out_; }  ///< stopped by the deadline
  [[nodiscard]] double unit() const { return unit_; }

 private:
  struct Box {
    Eigen::VectorXd lo, hi;
    int born = 0;  // the level at which it joined its union: only new boxes are pulled further
  };
  using Union = std::vector<Box>;
  // Rows a.z <= b with only their non-zeros (equalities as two rows), for fast propagation.
  struct Rows {
    std::vector<int> start{0};
    std::vector<int> col;
    std::vector<double> val;
    std::vector<double> rhs;
    void Add(const Polytope& p, int offset);
  };
  // One pass; false if a row cannot hold in the box. *changed: some bound tightened.
  static bool Propagate(const Rows& rows, double* lo, double* hi, bool* changed);
  // The box of x_v over edge e = (v, w) with x_w in `to`; false if propagation proves none.
  bool Pull(EdgeId e, const Box& to, Box* out);
  // Adds `add` to v's current union at level k; returns whether the union grew.
  bool Grow(VertexId v, const Box& add, int k);
  // v's union at level k (its last snapshot at or before k); nullptr if empty.
  const Union* At(VertexId v, int k) const;

  const GraphOfConvexSets& g_;
  double unit_;
  int max_level_;
  int max_boxes_;
  int levels_ = 0;
  bool fixpoint_ = false;
  bool timed_out_ = false;
  long long propagations_ = 0;
  std::vector<Box> set_box_;                              // bounding box of X_v (propagation)
  std::vector<char> set_empty_;                           // propagation proved X_v empty
  std::vector<char> saturated_;                           // the union holds the whole set box
  std::vector<Rows> edge_rows_;                           // X_u, X_v and e's rows over [x_u; x_v]
  std::vector<Union> current_;                            // the union at the level being built
  std::vector<std::vector<std::pair<int, Union>>> history_;  // (level, union from that level on)
};

}  // namespace gcs::internal
