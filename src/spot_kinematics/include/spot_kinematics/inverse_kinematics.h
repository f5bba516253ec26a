#pragma once
/// @file
/// Closed-form leg inverse kinematics (paper eq. 7, re-derived on the URDF's own chain).
///
/// Per leg, from the foot sphere centre p in the body frame:
///  1. hip_x: p' = p - hip_x_origin must lie on the cylinder of radius |r| around the hip_x axis,
///     r = y-offset of the leg plane (hip_y_origin.y + knee_origin.y + foot_offset.y = L1);
///     q_hx = atan2(p'_z, p'_y) + acos(L1 / hypot(p'_y, p'_z)) (foot below the hip).
///  2. knee: law of cosines on the sagittal two-link chain whose links are the knee origin
///     (L2 = |(0.025, -0.3205)| = 0.32147, leaning forward by delta = 0.0779 rad) and the foot
///     offset (L3 = 0.3365): q_kn = (alpha_knee - alpha_foot) -/+ acos(D). This is the SPOT_NOTES
///     sec. 6 correction (hy = hy' + delta, kn = kn' - delta) built in, not bolted on.
///  3. hip_y from the angle of the sagittal target minus the angle of the two-link vector.
/// Every length comes from the loaded Model. The target is the sphere CENTRE: add
/// model.foot_radius to a ground contact point's z (see FootTargetFromContact()).

#include <array>
#include <optional>
#include <string>

#include "spot_kinematics/model.h"

namespace spot_kinematics {

/// Which of the two knee solutions.
enum class KneeBranch {
  kBackward,  ///< knee points backward, q_knee < 0: what Spot uses (default)
  kForward,   ///< mirrored solution, q_knee > delta (outside Spot's knee limits in practice)
};

enum class IkStatus {
  kSuccess,
  kTooFar,           ///< target beyond the fully stretched leg (D > 1)
  kTooClose,         ///< target closer to the hip_y axis than the folded leg reaches (D < -1)
  kInsideHipOffset,  ///< target within the hip_x offset cylinder (|p'_yz| < |L1|)
  kJointLimit,       ///< a closed-form solution exists but violates a joint limit
  kNonFinite,        ///< target contains NaN/inf
};

[[nodiscard]] const char* ToString(IkStatus status);

/// Result of one leg's IK. q is meaningful for kSuccess, and for kJointLimit (the unclamped
/// solution that violates the limit). For kJointLimit, joint/upper/limit name the limit.
struct LegIkResult {
  IkStatus status = IkStatus::kNonFinite;
  Eigen::Vector3d q = Eigen::Vector3d::Zero();  ///< (hip_x, hip_y, knee)
  int joint = -1;        ///< 0 hip_x, 1 hip_y, 2 knee: the violated limit (kJointLimit)
  bool upper = false;    ///< the violated limit is the upper one
  double limit = 0.0;    ///< value of the violated limit (rad)

  [[nodiscard]] bool is_success() const { return status == IkStatus::kSuccess; }
  /// Human-readable reason, naming the joint and limit when relevant.
  [[nodiscard]] std::string message(const Model& model, Leg leg) const;
};

/// Leg IK. @param foot_in_body foot sphere centre in the body frame.
/// @param limit_tol joint-limit slack (rad); a solution within limits +/- tol is accepted.
[[nodiscard]] LegIkResult LegInverseKinematics(const Model& model, Leg leg,
                                               const Eigen::Vector3d& foot_in_body,
                                               KneeBranch branch = KneeBranch::kBackward,
                                               double limit_tol = 1e-12);

/// Signed margin of a leg target inside the in-limit workspace (radian-like; positive inside):
/// the smallest distance (rad) of the closed-form solution's three joint angles to their limits,
/// lowered further by how far the target lies outside the geometric workspace (the excess of the
/// cosine-law value |D| - 1 beyond the stretched / folded leg, the relative depth inside the
/// hip_x offset cylinder). It is continuous across the workspace boundary, so a search can climb
/// it. margin >= 0 exactly when LegInverseKinematics(model, leg, p, branch, 0) succeeds (up to
/// round-off at the boundary; checked by test). Same cost as one IK.
/// @param q_out if not null, receives the solution without limit clamping (always finite for a
/// finite target; only meaningful as a configuration when the margin is >= 0).
/// @returns -infinity for a non-finite target.
[[nodiscard]] double LegWorkspaceMargin(const Model& model, Leg leg,
                                        const Eigen::Vector3d& foot_in_body,
                                        KneeBranch branch = KneeBranch::kBackward,
                                        Eigen::Vector3d* q_out = nullptr);

/// Leg FK in the body frame (sphere centre), the chain the IK inverts; no Data needed.
/// @param q_leg (hip_x, hip_y, knee).
[[nodiscard]] Eigen::Vector3d LegForwardKinematics(const Model& model, Leg leg,
                                                   const Eigen::Vector3d& q_leg);

/// Whole-robot IK for four feet (world sphere centres) and a base pose.
struct IkResult {
  IkStatus status = IkStatus::kNonFinite;  ///< first failing leg's status, or kSuccess
  Vector12d q = Vector12d::Zero();         ///< valid iff is_success()
  std::array<LegIkResult, kNumLegs> legs;
  std::optional<Leg> failed_leg;           ///< first leg that failed

  [[nodiscard]] bool is_success() const { return status == IkStatus::kSuccess; }
  [[nodiscard]] std::string message(const Model& model) const;
};

[[nodiscard]] IkResult InverseKinematics(const Model& model, const Eigen::Isometry3d& base,
                                         const std::array<Eigen::Vector3d, kNumLegs>& feet_world,
                                         KneeBranch branch = KneeBranch::kBackward);

/// Foot sphere centre for a ground contact point (flat ground under the foot): p + r e_z.
[[nodiscard]] inline Eigen::Vector3d FootTargetFromContact(const Model& model,
                                                           const Eigen::Vector3d& contact) {
  return contact + Eigen::Vector3d(0.0, 0.0, model.foot_radius);
}

}  // namespace spot_kinematics
