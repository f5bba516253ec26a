#pragma once
/// @file
/// Crawl gait from a front-foot pair plan (paper sec. IV-A: hind feet step into earlier
/// front-foot footholds), with IK-feasible stances and a statically stable swing phase.
///
/// Conventions: "feet" are ground CONTACT points (stone surface); the IK targets the foot
/// sphere centre model.foot_radius above them. Stance k's body pose follows the paper
/// (bodyPoseFromFootholds: mean of the feet, 0.45 m up, yaw from the feet). Because the mean of
/// four feet lies on (or beyond) the diagonal of every support triangle, a crawl needs a body
/// shift while a foot swings: each stance k >= 1 carries the `support` phase that led into it, a
/// body pose (shifted in x-y only) at which the three stance feet keep the CoM inside their
/// triangle by at least GaitOptions::com_margin, both at lift-off and at touch-down of the swing
/// foot, with every leg IK-feasible.

#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "spot_kinematics/body_pose.h"
#include "spot_kinematics/inverse_kinematics.h"
#include "spot_kinematics/model.h"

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
  [[nodiscard]] const Stone* find(const std::string& name) const;
};

/// Parses the footstep_planner plan JSON. Heights come from "left_z"/"right_z" when present,
/// else from the named stone in `terrain` (if given and found), else 0.
/// @throws InputError on malformed JSON / missing or mistyped fields / a step moving both feet.
[[nodiscard]] PairPlan parsePlan(const std::string& json_text, const Terrain* terrain = nullptr);
[[nodiscard]] PairPlan loadPlan(const std::string& path, const Terrain* terrain = nullptr);
/// Parses the terrain JSON (only stones' name, polygon, z are used). @throws InputError.
[[nodiscard]] Terrain parseTerrain(const std::string& json_text);
[[nodiscard]] Terrain loadTerrain(const std::string& path);

struct GaitOptions {
  BodyPoseOptions body;            ///< stance body height (default 0.45 m, paper)
  double com_margin = 0.02;        ///< m, CoM distance inside the support triangle when swinging
  double min_foot_separation = 0.2;  ///< m, no two footholds closer than this in x-y
  int max_shift_iterations = 12;   ///< body-shift iterations per support phase
};

/// The body pose held while a foot swings into a stance.
struct SupportPhase {
  BodyPose body;
  Vector12d q_liftoff = Vector12d::Zero();    ///< swing foot still at its old foothold
  Vector12d q_touchdown = Vector12d::Zero();  ///< swing foot at its new foothold
  Eigen::Vector3d com_liftoff = Eigen::Vector3d::Zero();
  Eigen::Vector3d com_touchdown = Eigen::Vector3d::Zero();
  double margin = 0.0;  ///< min signed distance of both CoMs inside the triangle (m)
};

struct Stance {
  std::array<Eigen::Vector3d, kNumLegs> feet;  ///< contact points, FL, FR, RL, RR
  std::optional<Leg> swing;                    ///< the foot that moved into this stance
  BodyPose body;
  Vector12d q = Vector12d::Zero();
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  std::optional<SupportPhase> support;  ///< set iff swing is set
};

enum class GaitStatus { kSuccess, kUnreachable };

struct GaitResult {
  GaitStatus status = GaitStatus::kUnreachable;
  std::vector<Stance> stances;  ///< on failure: the stances built so far
  int failed_plan_step = -1;    ///< plan step index that could not be executed
  std::optional<Leg> failed_leg;
  std::string message;          ///< foot and reason on failure
  int hind_steps_skipped = 0;   ///< front steps not followed by a hind step (none reachable)
  [[nodiscard]] bool is_success() const { return status == GaitStatus::kSuccess; }
};

/// Builds the crawl gait. The initial hind feet stand on the start stones one hip spacing
/// (front hip_x.x - rear hip_x.x, from the model) behind the front feet, along the plan's overall
/// heading. Each front step is followed, when some earlier front foothold of the same side keeps
/// the stance and its swing phase feasible, by the hind foot of that side stepping into the most
/// advanced such foothold.
[[nodiscard]] GaitResult buildGait(const Model& model, const PairPlan& plan, const Terrain& terrain,
                                   const GaitOptions& options = {});

/// Gait JSON (keys of issue 3 plus "support" per stance and "status").
[[nodiscard]] std::string gaitToJson(const Model& model, const GaitResult& gait);

/// Signed distance of p inside the triangle abc (positive inside), in x-y.
[[nodiscard]] double triangleMargin(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                                    const Eigen::Vector2d& b, const Eigen::Vector2d& c);
/// True if p is inside the convex hull of the four points (x-y), with tolerance tol.
[[nodiscard]] bool insideConvexHull(const Eigen::Vector2d& p,
                                    const std::array<Eigen::Vector3d, kNumLegs>& pts,
                                    double tol = 1e-9);

}  // namespace spot_kinematics
