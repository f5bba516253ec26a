#pragma once
/// @file
/// Crawl gait from a front-foot pair plan (paper sec. IV-A: hind feet step into earlier
/// front-foot footholds), with IK-feasible stances and a statically stable swing phase.
///
/// Conventions: "feet" are ground CONTACT points (stone surface); the IK targets the foot
/// sphere centre model.foot_radius above them.
///
/// Motion between stance k-1 and stance k (k >= 1), all with roll = pitch = 0:
///  1. the body shifts (four feet planted) from stance k-1's pose to the `support` pose;
///  2. the swing foot lifts off, moves and touches down, the body held at the support pose, at
///     which the CoM is >= GaitOptions::com_margin inside the three stance feet's triangle at
///     lift-off and at touch-down, every leg in reach and inside its joint limits;
///  3. the body shifts (four feet planted) to stance k's pose.
/// The body shifts are checked at 1/4, 1/2, 3/4 of the straight-line interpolation (IK; the CoM
/// inside the four feet's hull at 1/2). Stance k's pose is the paper's (BodyPoseFromFootholds: mean of
/// the feet, 0.45 m up, yaw from the feet) whenever that is feasible (IK, CoM in the hull, shift
/// from the support pose); otherwise (Stance::body_adjusted) the x, y, yaw found by the search
/// below, z unchanged. The paper's pose alone cannot carry a crawl: the mean of four feet lies on
/// the diagonal of every support triangle, and with 0.4 m front steps the swing foot is out of
/// reach from a support pose that is merely shifted toward the triangle.
///
/// Support poses are searched, not fixed: x, y, yaw and z (0.45 m above the mean foothold
/// height of the phase, lowered by up to GaitOptions::max_crouch when a far foot needs it)
/// maximise min(leg workspace margins (LegWorkspaceMargin, at lift-off, touch-down and halfway
/// through the shift), 4 rad/m x (CoM triangle margin - com_margin)) by a compass search from two
/// CoM-based starts, with a grid fallback, and stop at 0.05. Hind footholds are chosen by a
/// depth-first search with backtracking over the plan (see BuildGait()).

#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "spot_kinematics/body_pose.h"
#include "spot_kinematics/inverse_kinematics.h"
#include "spot_kinematics/model.h"

namespace terrain_io {
struct Terrain;
}  // namespace terrain_io

namespace spot_kinematics {

/// Malformed plan / terrain input (thrown by the parsers, message names the offending field).
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Side { kLeft, kRight };

/// One footstep pair of the planner: the front_left ("left") and front_right ("right") feet.
struct PlanStep {
  Eigen::Vector3d left = Eigen::Vector3d::Zero();   ///< z: "left_z", else the stone's z, else 0
  Eigen::Vector3d right = Eigen::Vector3d::Zero();
  std::string left_stone, right_stone;
  std::optional<Side> moved;  ///< null for steps[0]
};

struct PairPlan {
  std::string status;  ///< "optimal" | "feasible"
  double cost = 0.0;
  std::vector<PlanStep> steps;  ///< steps[0] is the start
};

struct Stone {
  std::string name;
  std::vector<Eigen::Vector2d> polygon;  ///< convex, either orientation
  double z = 0.0;
};

struct Terrain {
  std::vector<Stone> stones;
  /// The course's centreline (terrain_io::Terrain::centerline, a course that turns), or empty.
  /// BuildGait places the start's hind feet behind the front feet along its heading at the
  /// start, and its grid fallback tries the course heading at the front feet; empty: the plan's
  /// overall heading (first to last front-foot midpoint).
  std::vector<Eigen::Vector2d> centerline;
  [[nodiscard]] const Stone* find(const std::string& name) const;
};

/// Parses the footstep_planner plan JSON. Heights come from "left_z"/"right_z" when present,
/// else from the named stone in `terrain` (if given and found), else 0.
/// With a terrain, the plan is validated against it: every named stone ("left_stone",
/// "right_stone") exists, every foothold is on its named stone (on some stone if unnamed) within
/// 1e-6 m, and a given "left_z"/"right_z" is the stone's z.
/// @throws InputError on malformed JSON / missing or mistyped fields / a step moving both feet /
///   a foothold off its stone or an unknown stone name.
[[nodiscard]] PairPlan ParsePlan(const std::string& json_text, const Terrain* terrain = nullptr);
/// Reads (at most spot_io::kDefaultMaxInputBytes) and parses a plan file. @throws InputError.
[[nodiscard]] PairPlan LoadPlan(const std::string& path, const Terrain* terrain = nullptr);
/// Parses a terrain JSON with terrain_io's reader (terrain_io::ParseTerrainJson: the one set of
/// rules footstep_plan applies: convex polygons, finite numbers, unique valid names, start on the
/// stones, goal), keeping the stones' name, polygon (CCW) and z. @throws InputError naming the
/// JSON path.
[[nodiscard]] Terrain ParseTerrain(const std::string& json_text);
/// terrain_io::LoadTerrainFile() (size-limited) as ParseTerrain(). @throws InputError.
[[nodiscard]] Terrain LoadTerrain(const std::string& path);
/// terrain_io's terrain as this package's stones (name, polygon, z): the one conversion.
[[nodiscard]] Terrain FromTerrainIo(const terrain_io::Terrain& terrain);

struct GaitOptions {
  BodyPoseOptions body;            ///< stance body height (default 0.45 m, paper)
  double com_margin = 0.02;        ///< m, CoM distance inside the support triangle when swinging
  /// m, no two footholds closer than this in x-y: two foot spheres (2 x 0.036 m) plus ~5 cm for
  /// the swing foot to pass (terrain_gen grids start with the front feet 0.15 m apart).
  double min_foot_separation = 0.12;
  int max_shift_iterations = 30;   ///< compass-search polls per body-pose search
  /// m: a support pose may lower the body by up to this much below body.height to reach a far
  /// foot (stances keep the paper's height). 0 disables crouching.
  double max_crouch = 0.07;
  /// rad: the most the body yaw may change from one pose to the next: previous stance -> support
  /// pose -> stance, and previous stance -> stance. spot_wbc bounds the body orientation within
  /// its orientation_bound (0.1 rad) of the mid-yaw of consecutive stances at every knot, end
  /// states included, so two stances more than 2 x 0.1 rad apart cannot be joined; 0.18 leaves
  /// margin. Support poses and adjusted stances are searched inside this window; a paper pose
  /// outside it is adjusted (Stance::body_adjusted). A step the limit makes infeasible fails
  /// (or backtracks) like any other, its reason naming the limit. Infinity disables it.
  double max_yaw_change = 0.18;
  /// Revisits of earlier hind-foot choices (and of the initial hind spacing) allowed before the
  /// gait is declared unbuildable.
  int max_backtracks = 128;
  /// m: CoM margins preferred to com_margin, tried in the order given (margins <= com_margin are
  /// skipped): BuildGait() builds the whole gait with the first one that succeeds, and with
  /// com_margin only if none does (GaitResult::com_margin says which). Empty (default): com_margin
  /// alone. Why: the hind-foot search takes the first choice whose support phases hold
  /// com_margin, so a gait built with 0.04 m swings with the CoM 4-5 cm inside its triangle where
  /// other choices (catch-up steps, other hind footholds) allow 7 cm; in the simulator the
  /// body then tips over the triangle's edge during the swing (issue 12: development seeds
  /// 3000-3009, the flat families: 14 of 14 terrains whose gait builds with 0.07 m arrive, 19 of
  /// 32 with 0.04 m; docs/benchmarks_spot_sim.md).
  std::vector<double> preferred_com_margins;
};

/// The body pose held while a foot swings into a stance.
struct SupportPhase {
  BodyPose body;
  Vector12d q_liftoff = Vector12d::Zero();    ///< swing foot still at its old foothold
  Vector12d q_touchdown = Vector12d::Zero();  ///< swing foot at its new foothold
  Eigen::Vector3d com_liftoff = Eigen::Vector3d::Zero();
  Eigen::Vector3d com_touchdown = Eigen::Vector3d::Zero();
  double margin = 0.0;  ///< min signed distance of both CoMs inside the triangle (m)
  double leg_margin = 0.0;  ///< min LegWorkspaceMargin of all legs at lift-off / touch-down (rad)
};

struct Stance {
  std::array<Eigen::Vector3d, kNumLegs> feet;  ///< contact points, FL, FR, RL, RR
  std::optional<Leg> swing;                    ///< the foot that moved into this stance
  BodyPose body;
  Vector12d q = Vector12d::Zero();
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  std::optional<SupportPhase> support;  ///< set iff swing is set
  /// false: body is BodyPoseFromFootholds(feet); true: that pose was infeasible and body is the
  /// searched pose (same z).
  bool body_adjusted = false;
};

enum class GaitStatus { kSuccess, kUnreachable };

struct GaitResult {
  GaitStatus status = GaitStatus::kUnreachable;
  std::vector<Stance> stances;  ///< on failure: the stances built so far
  int failed_plan_step = -1;    ///< plan step index that could not be executed
  std::optional<Leg> failed_leg;
  std::string message;          ///< foot and reason on failure
  int hind_steps_skipped = 0;   ///< front steps not followed by a hind step (none reachable)
  int backtracks = 0;           ///< earlier hind-foot choices revisited by the search
  int catch_up_steps = 0;       ///< hind steps of the side opposite the front step (see BuildGait)
  /// m: the CoM margin the gait was built with (one of GaitOptions::preferred_com_margins, else
  /// GaitOptions::com_margin; on failure com_margin): every support phase's margin is >= it.
  double com_margin = 0.0;
  [[nodiscard]] bool is_success() const { return status == GaitStatus::kSuccess; }
};

/// Builds the crawl gait.
///
/// Start: the plan's front feet; the hind feet on the start stones about one hip spacing (front
/// hip_x.x - rear hip_x.x, from the model; 0.55 to 1.15 spacings are tried) behind the front feet
/// along the course's heading at the start front feet' midpoint (Terrain::centerline; without
/// one, the plan's overall heading, which on a course that turns points across the turn and
/// twisted the start stance by 45 deg on an L) (nearest stone points, centroids or vertices; behind the
/// front foot of their side, left hind left of right hind, min_foot_separation from every foot,
/// support triangles for the first front swings that hold the CoM margin).
///
/// Then every front step of the plan, in order (zero steps dropped), each followed by two
/// decisions: (1) the hind foot of the same side steps into an earlier front foothold of that side
/// (the paper; "no step" is the last option); (2) the other hind foot may take a catch-up step
/// into an earlier front foothold of its own side (first option only if it lags more than the hip
/// spacing behind its front foot, else last). Candidates are ahead of the hind foot, vacated by the
/// front foot and at least half the hip spacing behind it; they are tried nearest first to a
/// front-hind distance of (hip spacing - front step length / 2), which centres that distance on
/// the hip spacing, candidates that stagger the hind pair by more than 0.35 m last. A front step
/// that turns out infeasible backtracks to the latest decision with untried options (depth
/// first, up to GaitOptions::max_backtracks revisits), so a greedy choice cannot strand the gait.
///
/// On failure the result names the deepest plan step reached, its swing foot and the reason, and
/// keeps the stances built on the way there.
///
/// With GaitOptions::preferred_com_margins the whole search above runs with each preferred
/// margin in turn, then with com_margin; the first gait built is returned (failures: the
/// com_margin attempt's).
[[nodiscard]] GaitResult BuildGait(const Model& model, const PairPlan& plan, const Terrain& terrain,
                                   const GaitOptions& options = {});

/// SVG picture of the gait: an overview (stones, every foothold, the body path) and one panel
/// per stance around its body: the stones, four feet (front_left red, front_right blue,
/// rear_left orange, rear_right purple), the body outline (the rectangle through the four hips'
/// leg planes, from the model), the CoM; for a swing, the support triangle, the support pose's
/// outline (dashed), the touch-down CoM and the swing foot's move. A failed gait shows the
/// stances built and the reason in the title.
[[nodiscard]] std::string GaitToSvg(const Model& model, const GaitResult& gait,
                                    const Terrain& terrain);

/// Gait JSON (keys of issue 3 plus "support" per stance and "status").
[[nodiscard]] std::string GaitToJson(const Model& model, const GaitResult& gait);
/// Parses a gait file's JSON (GaitToJson()'s format, docs/formats.md): the one reader of gaits
/// (spot_wbc, spot_sim, spot_pipeline, spot_bridge read gaits through it). Checks:
///  - "status", if present, is "ok" (anything else is a partial gait);
///  - "joint_names", if present and `model` is given, equal the model's joint order;
///  - "stances" is a non-empty array; stance k has "feet" (fl, fr, rl, rr: [x, y, z]), "swing"
///    (null or absent for k = 0, a leg name for k >= 1), "body" {"xyz", "yaw"}, "q" (12 angles),
///    optional "com", and for k >= 1 "support" {"body", "q_liftoff", "q_touchdown", optional
///    "com_liftoff", "com_touchdown", "margin", "leg_margin"};
///  - a stance k >= 1 moves only its swing foot (1e-9 m);
///  - every number finite with magnitude <= 1e6 (metres and radians: larger is not a gait).
/// @throws InputError "SOURCE: /json/path: problem" (e.g. "g.json: /stances/2/q/3: not finite").
[[nodiscard]] std::vector<Stance> ParseGait(const std::string& json_text, const Model* model = nullptr,
                                            const std::string& source = "gait");
/// Reads (at most spot_io::kDefaultMaxInputBytes; unreadable is an InputError naming the file)
/// and parses a gait file; errors name `path`.
[[nodiscard]] std::vector<Stance> LoadGait(const std::string& path, const Model* model = nullptr);
/// A gait checked against the terrain it will be walked on: every foot of every stance lies on
/// a stone in x-y (within kGaitFootTolerance) at that stone's height (within
/// kGaitHeightTolerance). @throws InputError "SOURCE: /stances/K/feet/LEG (x, y, z) is on no
/// stone of TERRAIN_SOURCE ..." (or "is not at the height of stone 'NAME' ...").
inline constexpr double kGaitFootTolerance = 0.005;    ///< m, x-y
inline constexpr double kGaitHeightTolerance = 0.02;   ///< m (foot radius and rounding)
void CheckGaitOnTerrain(const std::vector<Stance>& stances, const Terrain& terrain,
                        const std::string& source = "gait",
                        const std::string& terrain_source = "the terrain");

/// Signed distance of p inside the triangle abc (positive inside), in x-y.
[[nodiscard]] double TriangleMargin(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                                    const Eigen::Vector2d& b, const Eigen::Vector2d& c);
/// True if p is inside the convex hull of the four points (x-y), with tolerance tol.
[[nodiscard]] bool InsideConvexHull(const Eigen::Vector2d& p,
                                    const std::array<Eigen::Vector3d, kNumLegs>& pts,
                                    double tol = 1e-9);

}  // namespace spot_kinematics
