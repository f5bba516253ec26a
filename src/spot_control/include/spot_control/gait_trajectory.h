#pragma once
/// @file
/// A reference trajectory straight from a crawl gait (spot_kinematics::BuildGait stances),
/// without the WBC: the fallback path and the test path of the simulator.
///
/// Phases, each with min-jerk timing s(u) = 10u^3 - 15u^4 + 6u^5 (zero velocity and
/// acceleration at both ends):
///   hold      initial_hold at stance 0
///   per stance k >= 1 (its swing leg L and support phase):
///     shift   >= shift_duration (see zmp_excursion): body from the previous body pose to
///             support(k).body (x, y, z, yaw by s(u)), all four feet fixed on their footholds;
///             then pre_swing_hold at that pose
///     swing   swing_duration: body at support(k).body; foot L from its old to its new foothold,
///             horizontally by s(u), vertically lifted by swing_height * 64 u^3 (1-u)^3 (apex at
///             mid-swing, zero slope at lift-off and touch-down)
///   final     final_shift_duration to the last stance's body pose, then final_hold
/// q at every knot (knot_dt apart) is the analytic IK of the four foot targets (sphere centres)
/// at the body pose, so stance feet do not slide; if a leg's target is in reach but beyond a
/// joint limit, the leg's closed-form solution is clamped to the limits; if it is out of reach,
/// that leg is interpolated in joint space between the phase's end configurations (both counted
/// in the stats).
/// Stance feet roll: their sphere centres move by r (dtheta_y, -dtheta_x) when the lower leg
/// turns by dtheta in world (rolling without slipping, horizontal stone), and the reference
/// follows (rolling_compensation); a foot lifts from where it rolled to.
/// v is the central difference of q. The quasi-static contact forces (sum = m g, zero moment
/// about the CoM in x-y, weighted least squares) unload a foot during the shift before its swing
/// and load it back during the shift after.

#include <limits>
#include <vector>

#include <spot_kinematics/data.h>
#include <spot_kinematics/gait.h>
#include <spot_kinematics/leg_clearance.h>
#include <spot_kinematics/model.h>

#include "spot_control/joint_trajectory.h"

namespace spot_control {

struct GaitTrajectoryOptions {
  double initial_hold = 0.2;          ///< s at stance 0
  double shift_duration = 0.8;        ///< s, minimum body shift duration before each swing
  /// m: each shift is slowed until its peak min-jerk acceleration a = 5.77 D / T^2 (D the shift
  /// distance) moves the zero-moment point by at most this: (h / g) a <= zmp_excursion, i.e.
  /// T >= sqrt(5.77 D h / (g zmp_excursion)), h the body height. A 28 cm shift (a hind step of
  /// spot_gait's first stance) takes 1.9 s, a 12 cm one 1.3 s. 0 disables the rule.
  double zmp_excursion = 0.02;
  double pre_swing_hold = 0.2;        ///< s at the support pose before the foot lifts
  double swing_duration = 0.6;        ///< s, each swing
  /// m: the swing's apex above the higher of its two footholds, at mid-swing: the lift above
  /// the straight path is swing_height + |height difference| / 2. (It was swing_height + the
  /// whole difference, 0.05-0.1 m higher on the heights family: a hind foot stepping up 0.17 m
  /// rose past its joint limits at mid-swing and the reference interpolated the leg in joint
  /// space, 120 leg-knots on heights seed 6.) Raised where the terrain asks for it
  /// (swing_terrain_clearance).
  double swing_height = 0.08;
  /// m: the swing foot's straight path (lift-off to touch-down, x-y) should pass every other
  /// foot on the side of the body's sagittal plane at least this far away. Where it does not,
  /// the path bulges outward (away from the body's midline) by the shortfall at mid-swing
  /// (16 u^2 (1-u)^2, zero velocity at both ends), at most swing_max_bulge. Why: on narrow
  /// stones the crawl puts feet near the midline and a swing foot passed 3-5 cm from a stance
  /// foot: the lower legs collided (6 of 25 falls on development seeds 0-3, summary.json
  /// self_collision_links), the swing leg's hip_x saturated against the other leg and its
  /// reaction rolled the body. 0 disables the bulge.
  double swing_clearance = 0.15;
  double swing_max_bulge = 0.08;      ///< m, see swing_clearance
  /// m: with a terrain (TrajectoryFromGait's SwingTerrain), each swing's lift is raised in steps
  /// of swing_lift_step up to swing_max_lift until the swing leg (upper leg, lower leg: the
  /// URDF's collision cylinders; the foot sphere) clears every stone by this at every knot of
  /// the swing outside the contact zones (kSwingFootContactZone; there the leg is in its stance
  /// configuration, which no lift changes: a flat-ground lower leg stands 2-4 cm clear, and a
  /// 3 cm target counted there raised 20 of 20 swings on a flat field); if no lift
  /// does, the lift with the largest clearance. Why: on the heights family (stones at +-0.1 m)
  /// the lift of swing_height + height difference left the foot clear of a higher stone while
  /// the lower leg, trailing ~0.2 m behind and above the foot, was not (issue 12). 0: off.
  double swing_terrain_clearance = 0.03;
  double swing_lift_step = 0.02;      ///< m, see swing_terrain_clearance
  double swing_max_lift = 0.24;       ///< m, see swing_terrain_clearance
  double final_shift_duration = 0.5;  ///< s
  double final_hold = 0.5;            ///< s
  double knot_dt = 0.005;             ///< s between knots
  double gravity = 9.81;              ///< m/s^2 for the contact forces
  /// Follow the rolling of the stance feet's spheres (see the file comment). Off: the sphere
  /// centres stay fixed, which the rigid sphere can only do by sliding.
  bool rolling_compensation = true;
  /// Add internal forces (TorqueAwareContactForces) to the quasi-static contact forces so the
  /// feed-forward torques stay within the effort limits: with spot_macro's 50 kg the vertical
  /// forces alone ask 1.1-1.7x the 45 N m hip_y limit of a front leg whose foot is 0.26 m behind
  /// its hip while a hind foot swings (measured, flat 0.25 m steps), and the leg yields.
  bool torque_aware_forces = true;
  double force_friction = 0.5;  ///< friction pyramid of those forces (the sim's mu is 0.8)
  /// Replace each support pose of the gait (the body pose held while a foot swings) by the pose
  /// found by SearchSupportPose(): the gait's poses keep the CoM only 2 cm inside the support
  /// triangle and ignore the effort limits (see torque_aware_forces).
  bool search_support = true;
  double support_com_margin = 0.05;    ///< m, wanted CoM margin in the support triangle
  double support_leg_margin = 0.05;    ///< rad, wanted LegWorkspaceMargin of every leg
  double support_torque_ratio = 0.85;  ///< wanted max |tau_ff| / effort of the static torques
  double support_search_radius = 0.25; ///< m, x-y search box half-width around the gait's pose
  /// m, wanted clearance of every leg's upper and lower leg from the stones higher than its own
  /// foothold (by more than kHigherStoneStep) at the searched support poses: at the swing's
  /// lift-off and touch-down and at 1/4, 1/2, 3/4 of the body shift into the pose (0: off; only
  /// with a SwingTerrain). Why: on the heights family a stance leg's lower leg, which trails
  /// about 0.2 m behind and above its foot, reached 1.3-6.6 cm into a higher stone behind the
  /// foot in the reference (held-out seeds 1000-1009), and the run ended with that lower leg on
  /// the stone (docs/benchmarks_spot_sim.md, issue 12). On terrain without height steps it
  /// changes nothing.
  double support_stance_clearance = 0.03;
};

/// m: a stone counts as higher than a foothold (for support_stance_clearance and
/// swing_terrain_clearance) if its top is more than this above the foothold's.
inline constexpr double kHigherStoneStep = 0.01;

struct GaitTrajectoryStats {
  int knots = 0;
  int ik_fallbacks = 0;  ///< leg-knots interpolated in joint space because IK failed (out of reach)
  int ik_clamped = 0;    ///< leg-knots clamped to a joint limit (in reach, beyond a limit)
  int bulged_swings = 0;         ///< swings whose path bulges outward (swing_clearance)
  double max_swing_bulge = 0.0;  ///< m, the largest bulge
  /// Over the support poses used (with search_support): the smallest CoM margin in the support
  /// triangle (m), the smallest leg workspace margin (rad), the largest static torque ratio.
  double min_support_com_margin = std::numeric_limits<double>::infinity();
  double min_support_leg_margin = std::numeric_limits<double>::infinity();
  double max_support_torque_ratio = 0.0;
  /// With a SwingTerrain: swings whose lift was raised (swing_terrain_clearance), the largest
  /// lift used (m), the smallest clearance of a swing leg over its swing outside the contact
  /// zones (m, as checked by swing_terrain_clearance), and the smallest clearance of a stance leg's upper or lower leg
  /// at the support poses (lift-off and touch-down of every swing) and the stances (m): a stance
  /// shin in or near a stone is the foothold's problem, not the swing's.
  int raised_swings = 0;
  double max_swing_lift = 0.0;
  double min_swing_clearance = std::numeric_limits<double>::infinity();
  double min_stance_leg_clearance = std::numeric_limits<double>::infinity();
  /// With a SwingTerrain and search_support: the smallest SupportPoseScore::stance_clearance of
  /// the support poses used (m; the legs against the stones higher than their footholds).
  double min_support_stance_clearance = std::numeric_limits<double>::infinity();
};

/// Inside the foot's contact zone (m: its sphere centre this close to its lift-off or touch-down
/// position) the swing leg's clearance is not checked: there the foot stands on, or sets down
/// on, its own stone (footholds are >= 5 cm inside their stones, so the sphere reaches no edge)
/// and the leg is in its stance configuration.
inline constexpr double kSwingFootContactZone = 0.04;

/// The terrain the swings must clear (the stones as the planner believes them, not shrunk) and
/// the legs' collision shapes (spot_kinematics::LoadLegShapes of the model's URDF).
struct SwingTerrain {
  const spot_kinematics::Terrain* terrain = nullptr;
  const spot_kinematics::LegShapes* shapes = nullptr;
};

/// How well a body pose supports a swing (at lift-off and at touch-down of the swing foot).
struct SupportPoseScore {
  double com_margin = 0.0;    ///< m, min CoM distance inside the three stance feet's triangle
  double leg_margin = 0.0;    ///< rad, min spot_kinematics::LegWorkspaceMargin of the four legs
  double torque_ratio = 0.0;  ///< max |tau| / effort of the static torques with the
                              ///< TorqueAwareContactForces of the three stance feet
  /// m, with a terrain: the smallest clearance of a leg (upper or lower leg) from the stones
  /// higher than its foothold (kHigherStoneStep), at lift-off, touch-down and along the shift
  /// from `shift_from`; +infinity without a terrain or with no higher stone.
  double stance_clearance = std::numeric_limits<double>::infinity();
};

/// @throws std::invalid_argument if stances is empty, a stance k >= 1 has no swing or support
///   phase, or an option is not positive (holds may be 0).
[[nodiscard]] JointTrajectory TrajectoryFromGait(const spot_kinematics::Model& model,
                                                 const std::vector<spot_kinematics::Stance>& stances,
                                                 const GaitTrajectoryOptions& options = {},
                                                 GaitTrajectoryStats* stats = nullptr);
/// The same with each swing's lift chosen against `terrain` (swing_terrain_clearance).
/// @throws std::invalid_argument as above, or if terrain.terrain or terrain.shapes is null.
[[nodiscard]] JointTrajectory TrajectoryFromGait(const spot_kinematics::Model& model,
                                                 const std::vector<spot_kinematics::Stance>& stances,
                                                 const GaitTrajectoryOptions& options,
                                                 GaitTrajectoryStats* stats,
                                                 const SwingTerrain& terrain);

/// The swing foot's contact point at phase u in [0, 1] of a swing from a to b (the file
/// comment's profile): horizontally a + MinJerk(u) (b - a) + 16 u^2 (1-u)^2 bulge, vertically
/// a.z + MinJerk(u) (b.z - a.z) + lift 64 u^3 (1-u)^3.
[[nodiscard]] Eigen::Vector3d SwingContactPoint(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                                const Eigen::Vector2d& bulge, double lift, double u);

/// The outward offset (world x-y, at mid-swing) of the swing of `swing` from feet_before to
/// feet_after with the body at `body`: along the body's y away from its midline (+y for the
/// left legs), by the largest shortfall of clearance - distance(other foot, straight path) over
/// the other feet on the path's inner side, at most max_bulge; zero if none falls short.
[[nodiscard]] Eigen::Vector2d SwingBulge(const std::array<Eigen::Vector3d, 4>& feet_before,
                                         const std::array<Eigen::Vector3d, 4>& feet_after, Leg swing,
                                         const spot_kinematics::BodyPose& body, double clearance,
                                         double max_bulge);

/// Min-jerk progress s(u), u clamped to [0, 1].
[[nodiscard]] double MinJerk(double u);

/// Quasi-static contact forces (vertical, on the feet) that hold mass*g at the CoM with the feet
/// of weight w > 0 (weighted least-norm: f_i = w_i (a + b.(p_i - c))); feet with w = 0 carry
/// nothing. Negative solutions are clipped to 0 and the rest rescaled to sum m g.
[[nodiscard]] std::array<Eigen::Vector3d, 4> StaticContactForces(
    const std::array<Eigen::Vector3d, 4>& feet, const std::array<double, 4>& weight,
    const Eigen::Vector3d& com, double weight_force);

/// Contact forces with the same net force and moment about data.com as f0 (vertical forces, e.g.
/// StaticContactForces) plus internal forces between the loaded feet (weight > 0) that minimise
/// sum_j (tau_j / effort_j)^2 (reweighted `reweighting_iterations` times toward the largest
/// ratios), tau = gravity compensation - J^T f, regularised by 1e-6 |df_i|^2 / weight_i; the
/// correction is scaled down until every loaded foot is inside the friction pyramid `friction`.
/// @pre spot_kinematics::ComputeKinematics(model, data, base, q) ran at the configuration.
[[nodiscard]] std::array<Eigen::Vector3d, 4> TorqueAwareContactForces(
    const spot_kinematics::Model& model, spot_kinematics::Data& data,
    const std::array<Eigen::Vector3d, 4>& f0, const std::array<double, 4>& weight, double gravity,
    double friction, int reweighting_iterations = 3);

/// Scores a support pose for the swing of `swing` from feet_liftoff to feet_touchdown (contact
/// points). q_out, if given, receives the IK of both configurations (unclamped where out of reach).
[[nodiscard]] SupportPoseScore ScoreSupportPose(
    const spot_kinematics::Model& model, spot_kinematics::Data& data,
    const spot_kinematics::BodyPose& body, const std::array<Eigen::Vector3d, 4>& feet_liftoff,
    const std::array<Eigen::Vector3d, 4>& feet_touchdown, Leg swing, double gravity,
    double friction, std::array<spot_kinematics::Vector12d, 2>* q_out = nullptr,
    const SwingTerrain* terrain = nullptr, const spot_kinematics::BodyPose* shift_from = nullptr);

/// The support pose (x, y, yaw; z kept) that maximises min((leg margin - support_leg_margin) /
/// 0.1 rad, (CoM margin - support_com_margin) / 3 cm, (support_torque_ratio - torque ratio) /
/// 0.15): a 13 x 13 grid of +-support_search_radius around `start`, then a compass search.
[[nodiscard]] spot_kinematics::BodyPose SearchSupportPose(
    const spot_kinematics::Model& model, spot_kinematics::Data& data,
    const spot_kinematics::BodyPose& start, const std::array<Eigen::Vector3d, 4>& feet_liftoff,
    const std::array<Eigen::Vector3d, 4>& feet_touchdown, Leg swing,
    const GaitTrajectoryOptions& options, SupportPoseScore* score = nullptr,
    const SwingTerrain* terrain = nullptr, const spot_kinematics::BodyPose* shift_from = nullptr);

}  // namespace spot_control
