#include "spot_wbc/centroidal_chain.h"

#include <stdexcept>
#include <string>

namespace spot_wbc {

CentroidalChain::CentroidalChain(const spot_kinematics::Model& model) {
  if (model.bodies.size() > kMaxBodies || model.bodies.empty()) {
    throw std::invalid_argument("CentroidalChain: expected 1.." + std::to_string(kMaxBodies) +
                                " bodies, got " + std::to_string(model.bodies.size()));
  }
  bodies.reserve(model.bodies.size());
  for (std::size_t i = 0; i < model.bodies.size(); ++i) {
    const spot_kinematics::Body& src = model.bodies[i];
    if (i > 0 && (src.parent < 0 || src.parent >= static_cast<int>(i))) {
      throw std::invalid_argument("CentroidalChain: body " + src.name +
                                  " does not come after its parent");
    }
    ChainBody b;
    b.parent = src.parent;
    b.placement_rotation = src.placement.linear();
    b.placement_translation = src.placement.translation();
    b.axis = src.axis;
    b.q_index = src.q_index;
    b.mass = src.mass;
    b.com = src.com;
    b.inertia = src.inertia;
    b.identity_placement = b.placement_rotation.isApprox(Eigen::Matrix3d::Identity(), 0.0) ||
                           (b.placement_rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() == 0.0;
    b.axis_k = skew<double>(b.axis);
    b.axis_k2 = b.axis_k * b.axis_k;
    bodies.push_back(b);
  }
  for (int l = 0; l < spot_kinematics::kNumLegs; ++l) {
    const auto& g = model.legs[static_cast<std::size_t>(l)];
    leg_bodies[static_cast<std::size_t>(l)] = g.bodies;
    foot_offset[static_cast<std::size_t>(l)] = g.foot_offset;
    // The per-leg chain must be hip -> upper -> lower with hip's parent the base.
    if (bodies[static_cast<std::size_t>(g.bodies[0])].parent != 0 ||
        bodies[static_cast<std::size_t>(g.bodies[1])].parent != g.bodies[0] ||
        bodies[static_cast<std::size_t>(g.bodies[2])].parent != g.bodies[1]) {
      throw std::invalid_argument("CentroidalChain: unexpected leg chain");
    }
  }
  // The per-leg decomposition (LegMassMoment, LegMomentum) needs every body to be the base or
  // in exactly one leg chain.
  std::vector<int> owner(bodies.size(), -1);
  owner[0] = 0;
  for (int l = 0; l < spot_kinematics::kNumLegs; ++l) {
    for (int b : leg_bodies[static_cast<std::size_t>(l)]) {
      if (b <= 0 || b >= static_cast<int>(bodies.size()) || owner[static_cast<std::size_t>(b)] != -1) {
        throw std::invalid_argument("CentroidalChain: a body in two legs or the base in a leg");
      }
      owner[static_cast<std::size_t>(b)] = l;
    }
  }
  for (std::size_t i = 0; i < owner.size(); ++i) {
    if (owner[i] == -1) {
      throw std::invalid_argument("CentroidalChain: body " + model.bodies[i].name +
                                  " is neither the base nor in a leg");
    }
  }
  total_mass = model.total_mass;
  foot_radius = model.foot_radius;
}

}  // namespace spot_wbc
