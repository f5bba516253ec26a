#pragma once
/// @file
/// @brief Options of the footstep planner (plain struct, every default documented).

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "gcs_core/solve_options.h"

namespace footstep_planner {

/// The a-priori direction of travel for the left-right margin (eq. 3 of the paper).
enum class Heading { kPlusX, kMinusX, kPlusY, kMinusY };

/// "+x", "-x", "+y", "-y" <-> Heading. ParseHeading returns nullopt for anything else.
std::optional<Heading> ParseHeading(const std::string& text);
const char* ToString(Heading heading);

/// Edge cost: `steps` = 1 per step; `steps+sq` = 1 + w ||x_v - x_u||^2 (eq. 5).
enum class CostKind { kSteps, kStepsPlusSquared };
std::optional<CostKind> ParseCostKind(const std::string& text);
const char* ToString(CostKind kind);

struct PlannerOptions {
  double step = 0.4;      ///< max |dx| and |dy| of the swing foot in one step [m]
  double sprawl_x = 0.5;  ///< max |x_left - x_right| after every step [m]
  double sprawl_y = 0.5;  ///< max |y_left - y_right| after every step [m]
  /// Left-right margin delta (eq. 3): n . (p_left - p_right) >= delta, n the left normal of
  /// `heading`, in every stance reached by a step. Default: off.
  std::optional<double> lr_margin;
  Heading heading = Heading::kPlusX;  ///< direction of travel for lr_margin. Default +x.
  /// Courses that turn: if not empty, a polyline (at least 2 points, consecutive ones distinct)
  /// whose direction is the heading of lr_margin instead of `heading`, per stance: for a stance
  /// on stones (a, b), the direction of the course's segment closest to the midpoint of the two
  /// stones' centroids (StanceLeftNormal). The stance's set then holds n . (l - r) >= delta with
  /// n that heading's left normal: a linear constraint per stone pair, so the graph stays a GCS.
  /// The sprawl box turns with it: |t . (l - r)| <= sprawl_x along the course's heading t and
  /// |n . (l - r)| <= sprawl_y across it (with a fixed heading it stays |x_l - x_r| <= sprawl_x,
  /// |y_l - y_r| <= sprawl_y), so sprawl_x stays the fore-aft and sprawl_y the lateral limit
  /// through a turn (issue 16: on the +y leg of an L, the world-frame box limited the feet's
  /// lateral distance to sprawl_x 0.3 while the lr margin asked for >= 0.3). The step box stays
  /// in x and y. E.g. terrain_io::GenerateCourseTerrain's centreline. Default: empty (the fixed
  /// `heading`).
  std::vector<Eigen::Vector2d> course;
  CostKind cost = CostKind::kSteps;   ///< default: number of steps
  double sq_weight = 1.0;             ///< w of the steps+sq cost [1/m^2]. Default 1.
  /// Each stone pair may be used up to this many times (vertex copies, Fig. 4), so a foot can step
  /// within one stone. Default 1: the swing foot always lands on another stone.
  int max_visits = 1;
  /// Minimum distance between the two feet after every step (eq. 6), enforced only in the final
  /// non-convex restriction. Default 0 = off.
  double min_separation = 0.0;
  /// 2.5-D terrains: the largest height difference between the stones of the two feet of a
  /// stance, and between the stone a foot leaves and the one it lands on [m]. Both are
  /// constraints on stone pairs (stones are flat), applied while the graph is built. Default
  /// 0.25 m (no effect on flat terrain).
  double max_step_up = 0.25;
  /// With the `steps` cost every feasible foothold of the chosen path costs the same: the planner
  /// then takes footholds up to this far inside their stones (and inside the sprawl limits)
  /// rather than on an edge, where a foot would slip [m]. 0: any point (LP vertices, on edges).
  /// Sets solve.centering. Default 0.05 m.
  double foot_margin = 0.05;
  /// Before the graph is built, a breadth-first search over stone pairs proves the goal
  /// unreachable without a single LP where it can: its pairs and steps are a superset of the
  /// graph's (a stance needs its stones within the sprawl and the step-up of each other, a step
  /// needs the two stones of the swing foot within `step` in x and y, exactly, by the polygons,
  /// and within max_step_up in height; the lr margin and the separation by their extreme
  /// points), so if it finds no way to the goal, neither can the graph. If it finds one, the
  /// graph is built as usual. Costs a few ms at 500 stones. Default on.
  bool reachability_precheck = true;
  /// The path search's cost-to-go (gcs::SolveOptions::cost_to_go, unless the caller set one):
  /// per foot, the steps it needs at least from where it stands to the goal, by a union of boxes
  /// per stone and step count, backwards from the goal (each foot alone, so the sum bounds
  /// every plan: every step moves one foot and costs at least 1). Knows that a foot at the back
  /// of a stone may need one more step than at its front, which the graph's step counts cannot.
  /// If a start foot cannot reach the goal at all, PlanFootsteps reports kInfeasible before
  /// building the graph. A few ms per plan at 500 stones. Default on.
  bool foot_reach_bound = true;
  /// The GCS solver's options (mode, rounding, preprocessing, time limit, ...).
  gcs::SolveOptions solve;
};

/// The left normal (unit) of the course's direction at its segment closest to p. @pre course has
/// at least 2 points.
Eigen::Vector2d CourseLeftNormal(const std::vector<Eigen::Vector2d>& course, const Eigen::Vector2d& p);

/// The left normal of lr_margin's heading for a stance whose left foot is on a stone with
/// centroid `left_centroid` and right foot on one with `right_centroid`: of `heading`, or of the
/// course at their midpoint (PlannerOptions::course).
Eigen::Vector2d StanceLeftNormal(const PlannerOptions& options, const Eigen::Vector2d& left_centroid,
                                 const Eigen::Vector2d& right_centroid);

/// The half extents in x and y of the sprawl box of a stance whose heading's left normal is n
/// (StanceLeftNormal): with a course, the axis-aligned hull of the box turned to the course
/// (|t.x| sprawl_x + |n.x| sprawl_y, |t.y| sprawl_x + |n.y| sprawl_y, t = (n.y, -n.x)); without
/// one, (sprawl_x, sprawl_y). Every stance has |x_l - x_r| and |y_l - y_r| within them.
Eigen::Vector2d SprawlExtents(const PlannerOptions& options, const Eigen::Vector2d& left_normal);

/// The largest length option accepted (step, sprawl, margins, separation, step-up): 10 m.
inline constexpr double kMaxPlannerLength = 10.0;
/// The largest time limit accepted: 10^6 s (the default, infinity, means none).
inline constexpr double kMaxPlannerTimeLimit = 1e6;

/// Checks every option is finite and in its documented range: step, sprawl_x, sprawl_y in
/// (0, 10] m; lr_margin in [-10, 10] m; sq_weight in [0, 10^6]; max_visits in [1, 16];
/// min_separation, foot_margin, max_step_up in [0, 10] m; solve.max_search_checks in
/// [0, 10^7]; solve.max_rounded_paths in [1, 10^5]; solve.max_rounding_trials in [1, 10^6];
/// solve.time_limit infinity (none) or in (0, 10^6] s; course empty or at least 2 finite points
/// within 10^4 m, consecutive ones distinct.
/// @throws std::invalid_argument naming the option and its flag ("option step (--step) must be
///   in (0, 10] m, got -1").
void CheckPlannerOptions(const PlannerOptions& options);

}  // namespace footstep_planner
