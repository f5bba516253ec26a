#pragma once
/// @file
/// spot_wbc's whole-body trajectory (the dense 1 kHz resampling plus the per-step knots) as the
/// reference spot_control's tracker follows (spot_control::JointTrajectory). Neither spot_sim
/// nor spot_control depends on spot_wbc, so the conversion lives here.

#include <vector>

#include <spot_control/joint_trajectory.h>
#include <spot_wbc/trajectory.h>

namespace spot_pipeline {

/// One knot of the result per dense sample, in order:
///  - t = sample.t, q = sample.joints, v = the joint part of sample.v (v[6..17]), copied exactly;
///  - base = Isometry(sample.position, sample.orientation) (the planned base pose, which the
///    runner uses for the start pose and the height-error fall check);
///  - contact_force: the knot forces of the step containing t, linear in time between its knots
///    (force ON the foot, world: spot_wbc's contact forces);
///  - in_contact: a foot is in contact over a knot interval if it is on its foothold at both
///    of its knots (KnotState::contact): spot_wbc holds it there over the interval and moves
///    it otherwise (lift-off and touchdown intervals are in the air);
///  - footholds: per step k, its swing leg lands on specs[k].end.feet[leg] at
///    step_start[k] + the step's duration (stance index k + 1);
///  - final_feet: the last step's end stance feet.
/// The step containing t is the last one with step_start <= t (a junction sample belongs to the
/// step that starts there).
/// @throws std::invalid_argument if dense is empty, plan has no steps, or specs, steps and
///   step_start differ in size.
/// @param hold_last_forces over each step's last knot interval [t_{N-2}, t_{N-1}] use the forces
///   of knot N-2 instead of interpolating toward knot N-1's (also at knot N-1 itself, i.e. at
///   the trajectory's last sample, which the runner holds after the end). Why it existed: in
///   spot_wbc's former forward-Euler model the forces of knot n acted over interval n, so knot
///   N-1's forces entered no dynamics constraint and the force cost drove them to ~0 (170 N
///   instead of 494 N measured). Since the exact integration (issue 12) knot N-1's forces act
///   and the reference is consistent only without it (spot_pipeline's default: off).
[[nodiscard]] spot_control::JointTrajectory JointTrajectoryFromWbc(
    const spot_wbc::GaitPlanResult& plan, const std::vector<spot_wbc::DenseSample>& dense,
    bool hold_last_forces = false);

}  // namespace spot_pipeline
