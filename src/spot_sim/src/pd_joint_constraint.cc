#include "pd_joint_constraint.h"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

namespace spot_sim::internal {

PdJointConstraint::PdJointConstraint(btMultiBody* body, int link, double max_torque)
    : btMultiBodyConstraint(body, body, link, body->getLink(link).m_parent, 1, true,
                            MULTIBODY_CONSTRAINT_1DOF_JOINT_MOTOR),
      max_torque_(max_torque) {}

void PdJointConstraint::finalizeMultiDof() {
  allocateJacobiansMultiDof();
  jacobianA(0)[6 + m_bodyA->getLink(m_linkA).m_dofOffset] = 1;
  m_numDofsFinalized = m_jacSizeBoth;
}

int PdJointConstraint::getIslandIdA() const {
  if (m_linkA < 0) return m_bodyA->getBaseCollider() ? m_bodyA->getBaseCollider()->getIslandTag() : -1;
  const auto* c = m_bodyA->getLink(m_linkA).m_collider;
  return c ? c->getIslandTag() : -1;
}

int PdJointConstraint::getIslandIdB() const {
  if (m_linkB < 0) return m_bodyB->getBaseCollider() ? m_bodyB->getBaseCollider()->getIslandTag() : -1;
  const auto* c = m_bodyB->getLink(m_linkB).m_collider;
  return c ? c->getIslandTag() : -1;
}

void PdJointConstraint::createConstraintRows(btMultiBodyConstraintArray& rows,
                                             btMultiBodyJacobianData& data,
                                             const btContactSolverInfo& info) {
  if (m_numDofsFinalized != m_jacSizeBoth) finalizeMultiDof();
  const double dt = info.m_timeStep;
  const double q = m_bodyA->getJointPos(m_linkA);
  const double gain = kp_ * dt + kd_;  // N m s / rad
  if (!(gain > 0.0)) return;           // no PD: nothing to constrain
  const double v_target = (kp_ * (q_ref_ - q) + kd_ * v_ref_ + tau_ff_) / gain;
  const double cfm = 1.0 / (dt * gain);
  const double max_impulse = max_torque_ * dt;

  btMultiBodySolverConstraint& row = rows.expandNonInitializing();
  const btVector3 zero(0, 0, 0);
  // fillMultiBodyConstraint computes the effective inverse inertia d = J M^-1 J^T into
  // m_jacDiagABInv = 1/d and returns the current (pre-solve, post-external-force) velocity.
  const double v_now = fillMultiBodyConstraint(row, data, jacobianA(0), jacobianB(0), zero, zero,
                                               zero, zero, 0.0, info, -max_impulse, max_impulse,
                                               false, 1, false, 0.0);
  const double d = row.m_jacDiagABInv > 0 ? 1.0 / row.m_jacDiagABInv : 0.0;
  const double inv = 1.0 / (d + cfm);
  row.m_jacDiagABInv = inv;
  row.m_rhs = (v_target - v_now) * inv;
  row.m_cfm = cfm * inv;
  row.m_orgConstraint = this;
  row.m_orgDofIndex = 0;
  const btVector3 axis = quatRotate(m_bodyA->getLink(m_linkA).m_cachedWorldTransform.getRotation(),
                                    m_bodyA->getLink(m_linkA).m_axes[0].m_topVec);
  row.m_contactNormal1.setZero();
  row.m_contactNormal2.setZero();
  row.m_relpos1CrossNormal = axis;
  row.m_relpos2CrossNormal = -axis;
}

}  // namespace spot_sim::internal
