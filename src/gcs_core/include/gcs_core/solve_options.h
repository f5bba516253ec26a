#pragma once
/// @file
/// @brief Options of SolveShortestPath, a plain struct with a documented default on every field.

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>

#include <Eigen/Core>

#include "gcs_core/warm_start.h"

namespace gcs {

/// How the shortest path is found.
enum class SolveMode {
  /// Convex relaxation, randomized rounding, convex restriction of each candidate path (the best
  /// wins). The relaxation's value is kept as a certified lower bound.
  kRelaxation,
  /// The exact mixed-integer program (binary flows) solved by branch and bound with Cbc; with
  /// norm costs, an outer-approximation loop around it. Reports incumbent and bound.
  kExact,
};

struct SolveOptions {
  SolveMode mode = SolveMode::kRelaxation;  ///< default: relaxation + rounding
  /// Remove edges that no simple s-t path can use (the two-flow LP test, Appendix A.2 of
  /// arXiv 2205.04422). Default off: it costs one LP per edge.
  bool preprocessing = false;
  /// Add the scalar two-cycle cuts (Drake PR #16397: phi_uv + phi_vu <= flow through u) to the
  /// relaxation. Default on (one row per two-cycle and endpoint).
  bool two_cycle_cuts = true;
  /// Relaxation: hold the two-cycle cuts back and add only those the solution violates, then
  /// re-solve, until none is violated: the same bound as with all of them, but without them the
  /// barrier's Cholesky factor stays sparse (they tie opposite edges together: 11x its flops on
  /// a 162-vertex footstep graph, measured), and few are ever violated. Default on.
  bool lazy_two_cycle_cuts = true;
  /// Also add their spatial versions (one row per inequality of the endpoint's set). Default off:
  /// on footstep graphs they multiply the relaxation's solve time by ~25 for little tightening
  /// (measured on the default terrain, docs/benchmarks.md).
  bool spatial_two_cycle_cuts = false;
  /// Leave redundant rows out of the relaxation (and of the MIP): each vertex set's rows that
  /// its other rows imply (one LP per row; the set's rows are repeated for every incident edge),
  /// and each edge-constraint row that the bounding boxes of its two vertex sets imply (e.g. a
  /// step limit no two points of the two stones can exceed; 2 dim LPs per vertex). The program
  /// is the same, only smaller: 40-45 % fewer rows on footstep graphs. Default on.
  bool drop_redundant_rows = true;
  /// Before the relaxation, a search over path prefixes: a greedy dive for a first path, then A*
  /// keyed by combinatorial lower bounds (constant cost terms, shortest-path distances to the
  /// target). Each prefix is checked by interval bound propagation (proves most infeasible
  /// prefixes without an LP), then by extending the parent's known point (one tiny LP), and only
  /// then by the whole prefix LP, warm-started. It often finds and certifies the optimum alone;
  /// otherwise its best path prunes every edge that cannot lead to a better one before the
  /// relaxation runs, and its bound is kept. At most this many prefix checks (~5-50 us each);
  /// 0 turns it off (the paper's relaxation + rounding alone). Skipped when a linear cost has no
  /// constant lower bound. Default 5000.
  int max_search_checks = 5000;
  /// The path search's heuristic also uses backward reachability boxes: for every vertex and
  /// cost level k, a box containing the points of its set from which the target can be reached
  /// at cost <= k (interval bound propagation backwards over the edge constraints, unions by box
  /// hulls: a superset, so the bound stays valid). A prefix is then keyed by the level of the
  /// box its head's points first meet, not only by the vertex's combinatorial distance: on sets
  /// chained by their edge constraints (stepping stones farther apart than a step) this is what
  /// makes the bound close. Used when the cost lower bounds have a positive unit (the smallest
  /// positive one). Default on.
  bool reach_heuristic = true;
  /// Reachability boxes: each vertex's reachable points at a level are covered by at most this
  /// many boxes (the two closest are hulled when there would be more). One box loses the "or"
  /// between edges that constrain different coordinates (move the left foot next, or the right
  /// one); on footstep graphs of 4-row fields 6 boxes certified 19 of 19 plannable fields, 3
  /// boxes 10, 1 box none (docs/benchmarks.md). If the search with them has not settled within
  /// 500 prefix checks, the boxes are rebuilt with twice as many, then four times as many (the
  /// last round gets the rest of max_search_checks). >= 1. Default 6.
  int reach_max_boxes = 6;
  /// The boxes are built only if the plain search (combinatorial heuristic) has not settled the
  /// problem within this many prefix checks: on sets that chain easily it settles at once, in
  /// less time than the boxes take. 0: build them before any search. >= 0. Default 200.
  int reach_after_checks = 200;
  /// An admissible cost-to-go that the caller knows from its problem (gcs_core knows none):
  /// cost_to_go(v, lo, hi) must be at most the cost of every path from any point x of X_v with
  /// lo <= x <= hi to the target (+inf if there is none; 0 is always valid). The path search
  /// keys each prefix by the largest of its own bounds and this one at the box it has
  /// propagated for the prefix's head, so a stronger value only prunes more; a value above the
  /// true cost-to-go would make lower_bound invalid. Called once per prefix the search makes
  /// (should take microseconds). Default: none.
  std::function<double(int v, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi)> cost_to_go;
  /// A re-solve after edits of the graph (see WarmStart): the earlier solve's path is the path
  /// search's first incumbent (if none of its edges was removed or changed), and its bound keys
  /// every prefix that has not yet used an edge added or changed since (so an edit far from the
  /// optimum needs only a short proof). Used by the path search only (max_search_checks > 0 and
  /// point-independent cost bounds); ignored if its source, target or revision does not fit the
  /// graph. Default: none.
  std::optional<WarmStart> warm_start;
  /// Exact mode: run relaxation + rounding first (its path seeds the branch and bound; when its
  /// bound already certifies the path, Cbc never runs). Off: Cbc alone, the plain MICP (for
  /// comparisons). Default on.
  bool exact_warm_start = true;
  /// The relaxation LP is solved by Clp's barrier. Off: the barrier's interior point is used as
  /// it is: its flows feed the rounding, and the lower bound is the weak-duality bound of its
  /// duals (valid at any solver tolerance). On: crossover to a vertex solution first, which
  /// costs 1.5-2x the barrier itself on footstep relaxations (docs/benchmarks.md). Norm costs
  /// always cross over: their rounds of tangent cuts re-solve by a warm-started dual simplex,
  /// which needs a basis. Default off.
  bool relaxation_crossover = false;
  /// Restriction of a path whose cost does not depend on the points (constant costs): pick the
  /// points deepest inside their vertex sets, each vertex's margin to its set's facets maximized
  /// up to this value (in the sets' units), instead of an arbitrary vertex of the LP, which lies
  /// on the boundary. 0 turns it off. Default 0.
  double centering = 0.0;
  /// Rounding: stop after this many distinct paths. Default 100.
  int max_rounded_paths = 100;
  /// Rounding: stop after this many random depth-first searches. Default 100.
  int max_rounding_trials = 100;
  /// Rounding: seed of the random generator (results are reproducible). Default 0.
  std::uint64_t rounding_seed = 0;
  /// Rounding: if no sampled path is feasible, a depth-first search along the flow that
  /// backtracks at infeasible prefixes (each check one small restriction LP) runs before the
  /// exact fallback, with at most this many checks. Default 2000.
  int max_guided_checks = 2000;
  /// Rounding: edges with relaxed flow below this are never followed. Default 1e-5.
  double flow_tolerance = 1e-5;
  /// Norm costs: stop adding tangent cuts when the epigraph values fall short of the true
  /// perspective terms by at most cut_tolerance * max(1, |relaxation value|) in total. The bound
  /// is valid at any tolerance; this only sets how close it is to the exact relaxation.
  /// Default 1e-6.
  double cut_tolerance = 1e-6;
  /// Norm costs: at most this many rounds of tangent cuts per solve. Default 100.
  int max_cut_rounds = 100;
  /// If every edge cost is an integer constant, every path cost is an integer, so the lower bound
  /// is rounded up to the next integer (a valid, often tight, certificate). Default on.
  bool integral_cost_bound = true;
  /// A plan whose gap (cost - bound) / cost is at most this is reported optimal. Default 1e-6.
  double optimality_gap = 1e-6;
  /// Wall-clock limit for the whole solve, in seconds. Default: none.
  double time_limit = std::numeric_limits<double>::infinity();
  /// Print progress and solver logs to stderr. Default off.
  bool verbose = false;
};

}  // namespace gcs
