#pragma once
// Internal: the joint PD law integrated implicitly inside Bullet's multibody constraint solver.

#include <BulletDynamics/Featherstone/btMultiBodyConstraint.h>

namespace spot_sim::internal {

/// One row on one revolute joint that makes the solver apply, for the step,
///   tau = Kp (q* - q - dt v') + Kd (v* - v') + tau_ff,   |tau| <= effort,
/// where v' is the joint velocity at the end of the step (so q + dt v' is the end position):
/// the backward-Euler PD. As a velocity constraint with constraint-force mixing:
///   v' = v_target - cfm * lambda,  lambda = tau dt,
///   v_target = (Kp (q* - q) + Kd v* + tau_ff) / (Kp dt + Kd),  cfm = 1 / (dt (Kp dt + Kd)).
/// This is the ODE/Bullet "spring as a soft constraint" identity (ERP/CFM from stiffness and
/// damping), exact for the linear law, solved together with the contacts. Not a Bullet motor.
class PdJointConstraint final : public btMultiBodyConstraint {
 public:
  PdJointConstraint(btMultiBody* body, int link, double max_torque);

  void SetTarget(double q_ref, double v_ref, double tau_ff, double kp, double kd) {
    q_ref_ = q_ref;
    v_ref_ = v_ref;
    tau_ff_ = tau_ff;
    kp_ = kp;
    kd_ = kd;
  }
  /// Torque applied in the last step (N m).
  [[nodiscard]] double AppliedTorque(double dt) { return getAppliedImpulse(0) / dt; }

  void finalizeMultiDof() override;
  int getIslandIdA() const override;
  int getIslandIdB() const override;
  void createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                            const btContactSolverInfo& info) override;
  void debugDraw(class btIDebugDraw*) override {}

 private:
  double max_torque_;
  double q_ref_ = 0.0, v_ref_ = 0.0, tau_ff_ = 0.0, kp_ = 0.0, kd_ = 0.0;
};

}  // namespace spot_sim::internal
