#include "spot_control/feedforward.h"

#include <memory>

#include <spot_kinematics/data.h>
#include <spot_kinematics/kinematics.h>

namespace spot_control {

spot_kinematics::Vector12d FeedforwardTorque(const spot_kinematics::Model& model,
                                             const Eigen::Isometry3d& base,
                                             const spot_kinematics::Vector12d& q,
                                             const std::array<Eigen::Vector3d, 4>* forces,
                                             double gravity) {
  thread_local std::unique_ptr<spot_kinematics::Data> data;
  thread_local const spot_kinematics::Model* data_model = nullptr;
  if (!data || data_model != &model) {
    data = std::make_unique<spot_kinematics::Data>(model);
    data_model = &model;
  }
  spot_kinematics::ComputeKinematics(model, *data, base, q);
  // Joint rows of the static equation S tau = -J_com^T (m g_vec) - sum J_i^T f_i, g_vec = -g e_z.
  spot_kinematics::Vector12d tau =
      model.total_mass * gravity * data->com_jacobian.row(2).tail<12>().transpose();
  if (forces != nullptr) {
    for (int l = 0; l < spot_kinematics::kNumLegs; ++l) {
      const auto L = static_cast<std::size_t>(l);
      tau -= data->foot_jacobian[L].rightCols<12>().transpose() * (*forces)[L];
    }
  }
  return tau;
}

}  // namespace spot_control
