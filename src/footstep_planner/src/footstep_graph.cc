#include "footstep_planner/footstep_graph.h"

#include "graph_edit.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <initializer_list>
#include <limits>
#include <map>
#include <optional>
#include <tuple>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace footstep_planner {
namespace {

using gcs::Polytope;
using terrain_io::Stone;
using terrain_io::Terrain;

Polytope StonePolytope(const Stone& s) { return Polytope(s.A(), s.b()); }

// {(l, r) : l in a, r in b, sprawl, lr margin}: the set of a stance on stones (a, b).
Polytope PairSet(const Stone& a, const Stone& b, const PlannerOptions& o) {
  const Polytope prod = Polytope::Product(StonePolytope(a), StonePolytope(b));
  const int extra = 4 + (o.lr_margin ? 1 : 0);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(extra, 4);
  Eigen::VectorXd bb(extra);
  // The heading's left normal, fixed or the course's at this pair of stones.
  const Eigen::Vector2d n = StanceLeftNormal(o, a.Centroid(), b.Centroid());
  // The sprawl box: in x and y, or turned to the course (t along it, n across).
  const Eigen::Vector2d t = o.course.empty() ? Eigen::Vector2d(1, 0) : Eigen::Vector2d(n.y(), -n.x());
  const Eigen::Vector2d m = o.course.empty() ? Eigen::Vector2d(0, 1) : n;
  A.row(0) << t.x(), t.y(), -t.x(), -t.y();
  A.row(1) << -t.x(), -t.y(), t.x(), t.y();
  A.row(2) << m.x(), m.y(), -m.x(), -m.y();
  A.row(3) << -m.x(), -m.y(), m.x(), m.y();
  bb.head<4>() << o.sprawl_x, o.sprawl_x, o.sprawl_y, o.sprawl_y;  // bb(4): the lr margin
  if (o.lr_margin) {
    A.row(4) << -n.x(), -n.y(), n.x(), n.y();  // -n.(l - r) <= -delta
    bb(4) = -*o.lr_margin;
  }
  return prod.Intersect(Polytope(A, bb));
}

// Edge constraint on z = [l_u, r_u, l_v, r_v]: the stance foot stays, the swing foot moves at most
// `step` in x and y. moved == kNone: nothing moves (a zero-motion link).
Polytope StepConstraint(Moved moved, double step) {
  const int swing = moved == Moved::kLeft ? 0 : 2;
  const int stance = moved == Moved::kLeft ? 2 : 0;
  if (moved == Moved::kNone) {
    Eigen::MatrixXd C(4, 8);
    C << -Eigen::MatrixXd::Identity(4, 4), Eigen::MatrixXd::Identity(4, 4);
    return Polytope(Eigen::MatrixXd(0, 8), Eigen::VectorXd(0), C, Eigen::VectorXd::Zero(4));
  }
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(2, 8);
  C(0, stance) = -1;
  C(0, 4 + stance) = 1;
  C(1, stance + 1) = -1;
  C(1, 4 + stance + 1) = 1;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(4, 8);
  for (int k = 0; k < 2; ++k) {
    A(2 * k, swing + k) = -1;
    A(2 * k, 4 + swing + k) = 1;
    A(2 * k + 1, swing + k) = 1;
    A(2 * k + 1, 4 + swing + k) = -1;
  }
  return Polytope(A, Eigen::VectorXd::Constant(4, step), C, Eigen::VectorXd::Zero(2));
}

bool BoxesWithin(const terrain_io::BoundingBox2d& a, const terrain_io::BoundingBox2d& b, double d) {
  return a.min.x() - d <= b.max.x() && b.min.x() <= a.max.x() + d && a.min.y() - d <= b.max.y() &&
         b.min.y() <= a.max.y() + d;
}

// The stones' bounding boxes in a uniform grid of square cells: the stones whose box comes
// within a distance of a box, without a loop over every stone (the loop made graph building
// quadratic in the stone count: issue 15).
class StoneGrid {
 public:
  StoneGrid(const std::vector<terrain_io::BoundingBox2d>& boxes, double cell)
      : boxes_(boxes), cell_(cell > 0 && std::isfinite(cell) ? cell : 1.0) {
    for (int i = 0; i < static_cast<int>(boxes.size()); ++i) Insert(i);
  }

  // Adds stone i (boxes[i], appended to the vector after construction).
  void Insert(int i) {
    ForCells(boxes_[i], 0.0, [&](std::int64_t key) { cells_[key].push_back(i); });
  }

  // The stones whose box lies within d of box (BoxesWithin), ascending (the order of a loop
  // over all stones, so the graph is the same).
  void Near(const terrain_io::BoundingBox2d& box, double d, std::vector<int>* out) const {
    out->clear();
    ForCells(box, d, [&](std::int64_t key) {
      const auto it = cells_.find(key);
      if (it != cells_.end()) out->insert(out->end(), it->second.begin(), it->second.end());
    });
    std::sort(out->begin(), out->end());
    out->erase(std::unique(out->begin(), out->end()), out->end());
  }

 private:
  // The cell (x, y) as one map key: x in the high 32 bits, y in the low 32. Shifted as unsigned:
  // a left shift of a negative signed value is undefined behaviour in C++17 (UBSan found it for
  // every cell left of or below the origin).
  static std::int64_t Key(std::int64_t x, std::int64_t y) {
    return static_cast<std::int64_t>((static_cast<std::uint64_t>(x) << 32) ^
                                     (static_cast<std::uint64_t>(y) & 0xffffffffu));
  }
  template <typename F>
  void ForCells(const terrain_io::BoundingBox2d& b, double d, F&& f) const {
    const auto lo = [&](double v) { return static_cast<std::int64_t>(std::floor(v / cell_)); };
    const std::int64_t x0 = lo(b.min.x() - d), x1 = lo(b.max.x() + d);
    const std::int64_t y0 = lo(b.min.y() - d), y1 = lo(b.max.y() + d);
    for (std::int64_t x = x0; x <= x1; ++x)
      for (std::int64_t y = y0; y <= y1; ++y) f(Key(x, y));
  }

  const std::vector<terrain_io::BoundingBox2d>& boxes_;
  double cell_;
  std::unordered_map<std::int64_t, std::vector<int>> cells_;
};

// The cell size: about the typical stone, at least the step (a query then covers few cells).
double GridCell(const std::vector<terrain_io::BoundingBox2d>& boxes, double step) {
  std::vector<double> sizes;
  for (const auto& b : boxes) sizes.push_back(std::max(b.max.x() - b.min.x(), b.max.y() - b.min.y()));
  double median = step;
  if (!sizes.empty()) {
    std::nth_element(sizes.begin(), sizes.begin() + sizes.size() / 2, sizes.end());
    median = sizes[sizes.size() / 2];
  }
  return std::max({step, median, 1e-3});
}


// Can a foot step from stone a to stone b, i.e. are there points p in a, q in b with
// |p - q|_inf <= step? Exactly: b meets a + [-step, step]^2, a convex polygon whose edge normals
// are a's and the two axes, with support h(n) = h_a(n) + step |n|_1. Two convex polygons are
// disjoint iff some edge normal of one of them separates them (tolerance towards "they meet").
bool StepPossible(const Stone& a, const Stone& b, double step) {
  auto separated = [&](const Eigen::Vector2d& n) {
    double amax = -std::numeric_limits<double>::infinity(), amin = -amax;
    double bmax = amax, bmin = amin;
    for (const auto& v : a.vertices()) {
      amax = std::max(amax, n.dot(v));
      amin = std::min(amin, n.dot(v));
    }
    for (const auto& v : b.vertices()) {
      bmax = std::max(bmax, n.dot(v));
      bmin = std::min(bmin, n.dot(v));
    }
    const double grow = step * n.cwiseAbs().sum();
    const double tol = 1e-9 * (1.0 + std::abs(amax) + std::abs(bmin) + std::abs(amin) + std::abs(bmax));
    return amax + grow < bmin - tol || bmax < amin - grow - tol;
  };
  for (int i = 0; i < a.A().rows(); ++i)
    if (separated(a.A().row(i).transpose())) return false;
  for (int i = 0; i < b.A().rows(); ++i)
    if (separated(b.A().row(i).transpose())) return false;
  return !separated(Eigen::Vector2d(1, 0)) && !separated(Eigen::Vector2d(0, 1));
}

// max over the stone of n . p.
double Support(const Stone& s, const Eigen::Vector2d& n) {
  double m = -std::numeric_limits<double>::infinity();
  for (const auto& v : s.vertices()) m = std::max(m, n.dot(v));
  return m;
}

class Builder {
 public:
  using Clock = std::chrono::steady_clock;
  Builder(const Terrain& t, const PlannerOptions& o, std::optional<Clock::time_point> until)
      : t_(t), o_(o), boxes_(Boxes(t)), alive_(t.stones.size(), 1),
        grid_(boxes_, GridCell(boxes_, o.step)) {
    for (int k = 0; k < 3; ++k) step_constraints_.push_back(StepConstraint(static_cast<Moved>(k), o.step));
    StartClock(until);
  }

  // The deadline of a build or an edit: `until` if given (a plan's deadline, which its earlier
  // phases have used part of), else options.solve.time_limit from now.
  void StartClock(std::optional<Clock::time_point> until = std::nullopt) {
    timed_out_ = false;
    deadline_.reset();
    if (until) {
      deadline_ = until;
    } else if (std::isfinite(o_.solve.time_limit)) {
      deadline_ = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                     std::chrono::duration<double>(o_.solve.time_limit));
    }
  }

  FootstepGraph& graph() { return g_; }
  const Terrain& terrain() const { return t_; }
  int start_left_stone() const { return a0_; }
  int start_right_stone() const { return b0_; }
  bool timed_out() const { return timed_out_; }

  // Stone i disappears: every vertex (and copy) of a pair with it goes, with its edges.
  // @returns the vertices removed.
  int RemoveStone(int i) {
    alive_[i] = 0;
    int removed = 0;
    for (auto it = pairs_.begin(); it != pairs_.end();) {
      if (it->first.first == i || it->first.second == i) {
        for (gcs::VertexId v : it->second) {
          g_.graph.RemoveVertex(v);
          ++removed;
        }
        it = pairs_.erase(it);
      } else {
        ++it;
      }
    }
    return removed;
  }

  // A new stone (its index is the next one): the steps onto it from every pair vertex already
  // explored (and from the start), then the exploration from the new pairs, as Build() would
  // have done with the stone there from the beginning. Every existing vertex's other successors
  // exist already (Build explores every vertex it makes), so only pairs with the new stone, and
  // pairs first reached through them, are new.
  int AddStone(const Stone& stone) {
    const int c = static_cast<int>(t_.stones.size());
    t_.stones.push_back(stone);
    boxes_.push_back(stone.BoundingBox());
    alive_.push_back(1);
    grid_.Insert(c);
    std::vector<std::tuple<gcs::VertexId, int, int>> explored;
    explored.emplace_back(g_.source, a0_, b0_);
    for (const auto& [ab, copies] : pairs_) explored.emplace_back(copies.back(), ab.first, ab.second);
    for (const auto& [u, a, b] : explored) {
      if (OutOfTime()) break;
      const Polytope Xu = g_.graph.vertex(u).set;
      if (a >= 0 && BoxesWithin(boxes_[a], boxes_[c], o_.step)) TryStep(u, Xu, a, b, Moved::kLeft, c);
      if (b >= 0 && BoxesWithin(boxes_[b], boxes_[c], o_.step)) TryStep(u, Xu, a, b, Moved::kRight, c);
    }
    Explore();
    return c;
  }

  FootstepGraph Build() {
    BuildInPlace();
    return std::move(g_);
  }

  void BuildInPlace() {
    const auto t0 = std::chrono::steady_clock::now();
    const Eigen::Vector4d start(t_.start.left.x(), t_.start.left.y(), t_.start.right.x(),
                                t_.start.right.y());
    g_.source = AddVertex(Polytope::Point(start), {-1, -1, 0}, "start");
    const Polytope goal_poly = GoalPolytope();
    g_.target = AddVertex(Polytope::Product(goal_poly, goal_poly), {-1, -1, 0}, "goal");
    const int a0 = t_.FindStone(t_.start.left), b0 = t_.FindStone(t_.start.right);
    a0_ = a0;
    b0_ = b0;
    const Polytope start_set = Polytope::Point(start);
    if (o_.reachability_precheck) {
      const auto tp = Clock::now();
      const bool reachable = GoalReachableOnStones(goal_poly, a0, b0);
      g_.stats.precheck_ms = std::chrono::duration<double, std::milli>(Clock::now() - tp).count();
      if (!reachable && !timed_out_) {
        g_.stats.unreachable = true;
        g_.stats.build_ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        return;
      }
    }

    // The start itself may already be in the goal.
    if (goal_poly.Contains(t_.start.left, 1e-9) && goal_poly.Contains(t_.start.right, 1e-9)) {
      AddEdge(g_.source, g_.target, Moved::kNone, false);
    }
    // Edges out of the start: one foot to another stone.
    Expand(g_.source, start_set, a0, b0);
    if (o_.max_visits > 1) {
      // Stepping within the start stones: enter copy 0 of (a0, b0) with a zero-motion link.
      const auto v = PairVertexId(a0, b0);
      if (v) AddEdge(g_.source, *v, Moved::kNone, false);
    }
    Explore();
    g_.stats.timed_out = timed_out_;
    g_.stats.build_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }

 private:
  // Explores every pair in todo_: its steps, then the edge into the goal.
  void Explore() {
    while (!todo_.empty() && !OutOfTime()) {
      const auto [a, b] = todo_.front();
      todo_.pop_front();
      ++g_.stats.pairs_explored;
      const gcs::VertexId exit = pairs_.at({a, b}).back();
      Expand(exit, g_.graph.vertex(exit).set, a, b);
      // Into the goal.
      const Polytope& X = g_.graph.vertex(exit).set;
      if (BoxesWithin(boxes_[a], goal_box_, 0) && BoxesWithin(boxes_[b], goal_box_, 0) &&
          !X.Intersect(g_.graph.vertex(g_.target).set).IsEmpty())
        AddEdge(exit, g_.target, Moved::kNone, false);
    }
  }

  // PlannerOptions::reachability_precheck: breadth-first search over stone pairs (left, right)
  // with necessary conditions only (no LP), from the start pair to a pair of stones that both
  // meet the goal's box. Every vertex and edge of the graph maps to a pair and a move of it, so
  // false proves that the graph has no path. Stops (returning true) at the time limit.
  bool GoalReachableOnStones(const Polytope& goal_poly, int a0, int b0) {
    if (goal_poly.Contains(t_.start.left, 1e-9) && goal_poly.Contains(t_.start.right, 1e-9)) return true;
    // The search below never tests the start pair itself for the goal (a path may come back to it).
    if (BoxesWithin(boxes_[a0], goal_box_, 0) && BoxesWithin(boxes_[b0], goal_box_, 0)) return true;
    const int n = static_cast<int>(t_.stones.size());
    std::vector<std::vector<int>> steps(n);  // stones a foot on stone i can step to
    std::vector<char> steps_done(n, 0);
    std::vector<int> near;
    auto steps_from = [&](int a) -> const std::vector<int>& {
      if (!steps_done[a]) {
        steps_done[a] = 1;
        grid_.Near(boxes_[a], o_.step, &near);
        for (int c : near)
          if (c != a && alive_[c] && BoxesWithin(boxes_[a], boxes_[c], o_.step) &&
              std::abs(t_.stones[a].z() - t_.stones[c].z()) <= o_.max_step_up + 1e-12 &&
              StepPossible(t_.stones[a], t_.stones[c], o_.step))
            steps[a].push_back(c);
      }
      return steps[a];
    };

    // A stance on (a, b) is possible only if (PairVertexId's tests without the LP, and the lr
    // margin by the stones' extreme points).
    auto stance_possible = [&](int a, int b) {
      if (std::abs(t_.stones[a].z() - t_.stones[b].z()) > o_.max_step_up + 1e-12) return false;
      const auto& ba = boxes_[a];
      const auto& bb = boxes_[b];
      const Eigen::Vector2d sp = Sprawl(a, b);
      if (ba.min.x() - sp.x() > bb.max.x() || bb.min.x() - sp.x() > ba.max.x() ||
          ba.min.y() - sp.y() > bb.max.y() || bb.min.y() - sp.y() > ba.max.y())
        return false;
      if (!SeparationPossible(t_.stones[a], t_.stones[b])) return false;
      if (o_.lr_margin) {
        const Eigen::Vector2d normal = StanceLeftNormal(o_, t_.stones[a].Centroid(), t_.stones[b].Centroid());
        if (Support(t_.stones[a], normal) + Support(t_.stones[b], -normal) < *o_.lr_margin - 1e-9) return false;
      }
      return true;
    };
    auto in_goal = [&](int a) { return BoxesWithin(boxes_[a], goal_box_, 0); };
    std::unordered_set<std::int64_t> seen;
    std::deque<std::pair<int, int>> queue{{a0, b0}};
    seen.insert(static_cast<std::int64_t>(a0) * n + b0);
    long long pops = 0;
    while (!queue.empty()) {
      // Every 64 pairs taken (seen.size() passes multiples of 256 between two tests without
      // stopping on one, so testing it at those missed the deadline: 4 s past it at 10^5 stones).
      if ((++pops & 63) == 0 && OutOfTime()) return true;
      const auto [a, b] = queue.front();
      queue.pop_front();
      for (int side = 0; side < 2; ++side) {
        for (int c : steps_from(side == 0 ? a : b)) {
          const int na = side == 0 ? c : a, nb = side == 0 ? b : c;
          if (!seen.insert(static_cast<std::int64_t>(na) * n + nb).second) continue;
          if (!stance_possible(na, nb)) continue;
          if (in_goal(na) && in_goal(nb)) {
            g_.stats.precheck_pairs = static_cast<int>(seen.size());
            return true;
          }
          queue.push_back({na, nb});
        }
      }
    }
    g_.stats.precheck_pairs = static_cast<int>(seen.size());
    return false;
  }

  static std::vector<terrain_io::BoundingBox2d> Boxes(const Terrain& t) {
    std::vector<terrain_io::BoundingBox2d> boxes;
    boxes.reserve(t.stones.size());
    for (const auto& s : t.stones) boxes.push_back(s.BoundingBox());
    return boxes;
  }

  // The wall-clock deadline of options.solve.time_limit (graph building counts against it).
  bool OutOfTime() {
    if (!deadline_ || timed_out_) return timed_out_;
    timed_out_ = Clock::now() > *deadline_;
    return timed_out_;
  }

  Polytope GoalPolytope() {
    // The goal polygon is convex and CCW (validated): a Stone gives its H-representation.
    const Stone goal("goal", t_.goal);
    goal_box_ = goal.BoundingBox();
    return StonePolytope(goal);
  }

  gcs::VertexId AddVertex(Polytope set, PairVertex pv, std::string name) {
    const auto id = g_.graph.AddVertex(std::move(set), std::move(name));
    g_.vertices.push_back(pv);
    return id;
  }

  gcs::EdgeId AddEdge(gcs::VertexId u, gcs::VertexId v, Moved moved, bool is_step) {
    const auto e = g_.graph.AddEdge(u, v);
    g_.edges.push_back({moved});
    if (v == g_.target) {
      Eigen::MatrixXd C(4, 8);
      C << -Eigen::MatrixXd::Identity(4, 4), Eigen::MatrixXd::Identity(4, 4);
      g_.graph.AddEdgeConstraint(e, Polytope(Eigen::MatrixXd(0, 8), Eigen::VectorXd(0), C, Eigen::VectorXd::Zero(4)));
      return e;
    }
    g_.graph.AddEdgeConstraint(e, step_constraints_[static_cast<int>(is_step ? moved : Moved::kNone)]);
    if (!is_step) return e;
    g_.graph.AddEdgeCost(e, gcs::EdgeCost::Constant(1.0));
    if (o_.cost == CostKind::kStepsPlusSquared && o_.sq_weight > 0) {
      Eigen::MatrixXd M(4, 8);
      M << -Eigen::MatrixXd::Identity(4, 4), Eigen::MatrixXd::Identity(4, 4);
      g_.graph.AddEdgeCost(e, gcs::EdgeCost::SquaredNorm(std::sqrt(o_.sq_weight) * M));
    }
    if (o_.min_separation > 0) {
      gcs::MinNormConstraint c;
      c.M = Eigen::MatrixXd::Zero(2, 8);
      c.M(0, 4) = 1;
      c.M(0, 6) = -1;
      c.M(1, 5) = 1;
      c.M(1, 7) = -1;
      c.m = Eigen::VectorXd::Zero(2);
      c.r = o_.min_separation;
      g_.graph.AddEdgeNonconvexConstraint(e, c);
    }
    return e;
  }

  // The vertex (copy 0) of stone pair (a, b), created with its copies on first use; nullopt if the
  // pair's stance set is empty.
  std::optional<gcs::VertexId> PairVertexId(int a, int b) {
    const auto it = pairs_.find({a, b});
    if (it != pairs_.end()) return it->second.front();
    if (empty_pairs_.count({a, b})) return std::nullopt;
    if (std::abs(t_.stones[a].z() - t_.stones[b].z()) > o_.max_step_up + 1e-12) {  // 2.5-D
      empty_pairs_.insert({{a, b}, true});
      return std::nullopt;
    }
    // Stones farther apart than the sprawl can never hold a stance: no LP needed.
    const auto& ba = boxes_[a];
    const auto& bb = boxes_[b];
    const Eigen::Vector2d sp = Sprawl(a, b);
    if (ba.min.x() - sp.x() > bb.max.x() || bb.min.x() - sp.x() > ba.max.x() ||
        ba.min.y() - sp.y() > bb.max.y() || bb.min.y() - sp.y() > ba.max.y() ||
        !SeparationPossible(t_.stones[a], t_.stones[b])) {
      empty_pairs_.insert({{a, b}, true});
      return std::nullopt;
    }
    Polytope set = PairSet(t_.stones[a], t_.stones[b], o_);
    // The two centroids, if they make a stance, prove the set non-empty without an LP.
    std::optional<Eigen::VectorXd> centre;
    Eigen::Vector4d cc;
    cc << t_.stones[a].Centroid(), t_.stones[b].Centroid();
    if (set.Contains(cc, -1e-3)) centre = Eigen::VectorXd(cc);  // with a 1 mm margin
    else {
      Eigen::VectorXd lo, hi;  // each foot within its stone's bounding box
      StoneBoxes({a, b}, &lo, &hi);
      centre = set.FeasiblePointInBox(lo, hi);
    }
    if (!centre) {
      empty_pairs_.insert({{a, b}, true});
      return std::nullopt;
    }
    std::vector<gcs::VertexId> copies;
    for (int k = 0; k < o_.max_visits; ++k) {
      std::string name = t_.stones[a].name() + "|" + t_.stones[b].name();
      if (o_.max_visits > 1) name += "#" + std::to_string(k);
      copies.push_back(AddVertex(set, {a, b, k}, name));
      SetCentre(copies.back(), *centre);
    }
    // Chain the copies: a step within a stone, or a zero-motion link, to the next copy.
    for (int k = 0; k + 1 < o_.max_visits; ++k) {
      const gcs::VertexId u = copies[k], v = copies[k + 1];
      AddEdge(u, v, Moved::kNone, false);
      AddEdge(u, v, Moved::kLeft, true);
      AddEdge(u, v, Moved::kRight, true);
    }
    pairs_.emplace(std::make_pair(a, b), copies);
    todo_.push_back({a, b});
    return copies.front();
  }

  // The minimum separation (a non-convex constraint, absent from the relaxation) can hold on the
  // stones (a, b) only if their farthest points are at least min_separation apart; the farthest
  // pair of points of two convex polygons is a pair of vertices.
  bool SeparationPossible(const Stone& a, const Stone& b) const {
    if (o_.min_separation <= 0) return true;
    double far = 0;
    for (const auto& p : a.vertices())
      for (const auto& q : b.vertices()) far = std::max(far, (p - q).norm());
    return far >= o_.min_separation;
  }

  // Edges from vertex u (stones a, b; set X_u) moving one foot to another stone.
  void Expand(gcs::VertexId u, const Polytope Xu, int a, int b) {  // a copy: adding vertices moves the graph's sets
    for (Moved moved : {Moved::kLeft, Moved::kRight}) {
      const int from = moved == Moved::kLeft ? a : b;
      grid_.Near(boxes_[from], o_.step, &near_[static_cast<int>(moved) - 1]);
    }
    // Candidates in the order of the loop over all stones (stone, then left before right).
    std::size_t il = 0, ir = 0;
    const std::vector<int>& L = near_[0];
    const std::vector<int>& R = near_[1];
    while (il < L.size() || ir < R.size()) {
      if (OutOfTime()) return;
      const bool take_left = ir >= R.size() || (il < L.size() && L[il] <= R[ir]);
      const int c = take_left ? L[il++] : R[ir++];
      TryStep(u, Xu, a, b, take_left ? Moved::kLeft : Moved::kRight, c);
    }
  }

  // The step from vertex u (stones a, b; set X_u) moving one foot onto stone c, if it exists.
  void TryStep(gcs::VertexId u, const Polytope& Xu, int a, int b, Moved moved, int c) {
    const int from = moved == Moved::kLeft ? a : b;
    if (c == from || !alive_[c]) return;  // the swing foot lands on another stone (copies handle the rest)
    if (!BoxesWithin(boxes_[from], boxes_[c], o_.step)) return;
    ++g_.stats.candidates;
    if (std::abs(t_.stones[from].z() - t_.stones[c].z()) > o_.max_step_up + 1e-12) return;
    const int na = moved == Moved::kLeft ? c : a, nb = moved == Moved::kLeft ? b : c;
    const auto v = PairVertexId(na, nb);
    if (!v) return;
    if (Witness(u, *v, moved)) {  // a feasible step found by hand: no LP needed
      AddEdge(u, *v, moved, true);
      return;
    }
    ++g_.stats.candidates_lp;
    const Polytope joint = Polytope::Product(Xu, g_.graph.vertex(*v).set)
                               .Intersect(step_constraints_[static_cast<int>(moved)]);
    // Each foot lies in its stone's bounding box: interval propagation over that box proves
    // most empty steps without an LP.
    Eigen::VectorXd lo, hi;
    StoneBoxes({a, b, na, nb}, &lo, &hi);
    if (joint.IsEmptyInBox(lo, hi)) return;
    AddEdge(u, *v, moved, true);
  }

  // The box of stacked 2-D points, each in its stone's bounding box (in the order given).
  void StoneBoxes(std::initializer_list<int> stones, Eigen::VectorXd* lo, Eigen::VectorXd* hi) const {
    lo->resize(2 * static_cast<int>(stones.size()));
    hi->resize(lo->size());
    int k = 0;
    for (int stone : stones) {
      lo->segment<2>(k) = boxes_[stone].min;
      hi->segment<2>(k) = boxes_[stone].max;
      k += 2;
    }
  }

  void SetCentre(gcs::VertexId v, const Eigen::VectorXd& x) {
    if (static_cast<int>(centre_.size()) <= v) centre_.resize(v + 1);
    centre_[v] = Eigen::Vector4d(x);
  }

  // A central point of vertex v's set (computed once).
  Eigen::Vector4d Centre(gcs::VertexId v) {
    if (static_cast<int>(centre_.size()) <= v) centre_.resize(v + 1);
    if (!centre_[v]) {
      const auto p = g_.graph.vertex(v).set.FeasiblePoint();
      centre_[v] = p ? Eigen::Vector4d(*p) : Eigen::Vector4d::Constant(std::nan(""));
    }
    return *centre_[v];
  }

  // Tries a few explicit steps u -> v moving `moved` (stance foot at either set's centre, swing
  // foot from u's centre towards v's, clipped to the step) and checks every constraint. A hit
  // proves the edge's polytope non-empty without an LP; a miss proves nothing.
  bool Witness(gcs::VertexId u, gcs::VertexId v, Moved moved) {
    const Eigen::Vector4d cu = Centre(u);  // copies: Centre may grow the cache
    const Eigen::Vector4d cv = Centre(v);
    if (!cu.allFinite() || !cv.allFinite()) return false;
    const int sw = moved == Moved::kLeft ? 0 : 2, st = 2 - sw;
    const Polytope& Xu = g_.graph.vertex(u).set;
    const Polytope& Xv = g_.graph.vertex(v).set;
    const Eigen::Vector2d swing_u = cu.segment<2>(sw);
    const Eigen::Vector2d towards =
        swing_u + (cv.segment<2>(sw) - swing_u).cwiseMax(-o_.step).cwiseMin(o_.step);
    for (const Eigen::Vector2d& stance : {Eigen::Vector2d(cu.segment<2>(st)), Eigen::Vector2d(cv.segment<2>(st))}) {
      for (const Eigen::Vector2d& swing_v : {Eigen::Vector2d(cv.segment<2>(sw)), towards}) {
        if ((swing_v - swing_u).cwiseAbs().maxCoeff() > o_.step) continue;
        Eigen::Vector4d xu, xv;
        xu.segment<2>(sw) = swing_u;
        xu.segment<2>(st) = stance;
        xv.segment<2>(sw) = swing_v;
        xv.segment<2>(st) = stance;
        if (Xu.Contains(xu, 1e-9) && Xv.Contains(xv, 1e-9)) return true;
      }
    }
    // Then both swing points on the segment between the centres' swing feet (the foot leaves
    // its stone's side towards the other stone and lands on the near side of it), the stance at
    // either centre's or midway: most steps the two tries above miss are found here, each try
    // two Contains checks instead of an LP (87 % of the LPs were steps on field and wide seed 1000;
    // with these tries 401 -> 196 and 154 -> 37 LPs, the same graphs).
    const Eigen::Vector2d d = cv.segment<2>(sw) - swing_u;
    const Eigen::Vector2d mid = 0.5 * (cu.segment<2>(st) + cv.segment<2>(st));
    for (const Eigen::Vector2d& stance : {Eigen::Vector2d(cu.segment<2>(st)), Eigen::Vector2d(cv.segment<2>(st)), mid}) {
      for (const double alpha : {0.0, 0.1, 0.2, 0.3, 0.4, 0.5}) {
        Eigen::Vector4d xu;
        xu.segment<2>(sw) = swing_u + alpha * d;
        xu.segment<2>(st) = stance;
        if (!Xu.Contains(xu, 1e-9)) continue;
        for (const double beta : {0.0, 0.1, 0.2, 0.3, 0.4, 0.5}) {
          Eigen::Vector4d xv;
          xv.segment<2>(sw) = swing_u + (1.0 - beta) * d;
          xv.segment<2>(st) = stance;
          if ((xv.segment<2>(sw) - xu.segment<2>(sw)).cwiseAbs().maxCoeff() > o_.step) continue;
          if (Xv.Contains(xv, 1e-9)) return true;
        }
      }
    }
    return false;
  }

  Terrain t_;  // a copy: AddStone appends to it
  const PlannerOptions o_;
  // The sprawl box's half extents in x and y for a stance on stones (a, b) (SprawlExtents).
  Eigen::Vector2d Sprawl(int a, int b) const {
    if (o_.course.empty()) return {o_.sprawl_x, o_.sprawl_y};
    return SprawlExtents(o_, StanceLeftNormal(o_, t_.stones[a].Centroid(), t_.stones[b].Centroid()));
  }
  std::vector<terrain_io::BoundingBox2d> boxes_;
  std::vector<char> alive_;  // per stone: not removed (RemoveStone)
  StoneGrid grid_;
  int a0_ = -1, b0_ = -1;  // the start feet's stones
  std::vector<int> near_[2];  // Expand's candidates per moved foot (reused)
  std::optional<Clock::time_point> deadline_;
  bool timed_out_ = false;
  std::vector<std::optional<Eigen::Vector4d>> centre_;
  FootstepGraph g_;
  terrain_io::BoundingBox2d goal_box_;
  std::vector<Polytope> step_constraints_;
  std::map<std::pair<int, int>, std::vector<gcs::VertexId>> pairs_;
  std::map<std::pair<int, int>, bool> empty_pairs_;
  std::deque<std::pair<int, int>> todo_;
};

}  // namespace

FootstepGraph BuildFootstepGraph(const Terrain& terrain, const PlannerOptions& options) {
  CheckPlannerOptions(options);
  return Builder(terrain, options, std::nullopt).Build();
}

namespace internal {

FootstepGraph BuildFootstepGraphUntil(const Terrain& terrain, const PlannerOptions& options,
                                      std::optional<std::chrono::steady_clock::time_point> deadline) {
  CheckPlannerOptions(options);
  return Builder(terrain, options, deadline).Build();
}

struct EditableFootstepGraph::Impl {
  Impl(const Terrain& t, const PlannerOptions& o, std::optional<std::chrono::steady_clock::time_point> until)
      : builder(t, o, until) {}
  Builder builder;
};

EditableFootstepGraph::EditableFootstepGraph(const Terrain& terrain, const PlannerOptions& options,
                                             std::optional<std::chrono::steady_clock::time_point> deadline) {
  CheckPlannerOptions(options);
  impl_ = std::make_unique<Impl>(terrain, options, deadline);
  impl_->builder.BuildInPlace();
}

EditableFootstepGraph::~EditableFootstepGraph() = default;

const FootstepGraph& EditableFootstepGraph::graph() const { return impl_->builder.graph(); }
const Terrain& EditableFootstepGraph::terrain() const { return impl_->builder.terrain(); }
int EditableFootstepGraph::start_left_stone() const { return impl_->builder.start_left_stone(); }
int EditableFootstepGraph::start_right_stone() const { return impl_->builder.start_right_stone(); }
bool EditableFootstepGraph::timed_out() const { return impl_->builder.timed_out(); }

int EditableFootstepGraph::RemoveStone(int stone) {
  impl_->builder.StartClock();
  return impl_->builder.RemoveStone(stone);
}

int EditableFootstepGraph::AddStone(const Stone& stone) {
  impl_->builder.StartClock();
  return impl_->builder.AddStone(stone);
}

}  // namespace internal

}  // namespace footstep_planner
