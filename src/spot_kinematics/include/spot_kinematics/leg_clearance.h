#pragma once
/// @file
/// How far Spot's legs are from the terrain: the legs' collision shapes from the URDF (the ones
/// the simulator collides with the stones: a cylinder on each upper and lower leg, the foot
/// sphere) against the stones as prisms reaching down into the pit (spot_sim's stones), by
/// exact signed distances.
///
/// Why: on 2.5-D terrain (the heights family, stones at +-0.1 m) a foot can be clear of a
/// higher stone while its lower leg, which trails 0.2 m behind and above the foot, is not
/// (docs/benchmarks_spot_sim.md, issue 12: "a lower leg on a stone").

#include <array>
#include <string>

#include <Eigen/Core>

#include "spot_kinematics/data.h"
#include "spot_kinematics/gait.h"
#include "spot_kinematics/model.h"

namespace spot_kinematics {

/// A link's cylinder as a capsule: the segment a-b (in the link's frame) grown by radius. The
/// capsule contains the cylinder, so its clearance is a lower bound of the cylinder's.
struct LinkCapsule {
  int body = -1;  ///< index into Model::bodies
  Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

/// Per leg: the upper-leg and the lower-leg capsule (index 0, 1); the foot is Model's sphere.
struct LegShapes {
  std::array<std::array<LinkCapsule, 2>, kNumLegs> capsules{};
};

/// Reads the <collision> cylinder of every upper and lower leg link from URDF text (the URDF the
/// model was parsed from). @throws UrdfError if a link has no single cylinder collision.
[[nodiscard]] LegShapes ParseLegShapes(const Model& model, const std::string& urdf_xml);
/// ParseLegShapes() of a file (size-limited read). @throws UrdfError.
[[nodiscard]] LegShapes LoadLegShapes(const Model& model, const std::string& path);
/// LoadLegShapes(model, DefaultUrdfPath()).
[[nodiscard]] LegShapes LoadDefaultLegShapes(const Model& model);

/// Signed distance (m) of p to the stone as a prism: its polygon from its top z down to minus
/// infinity (the pit). Positive outside, negative inside (minus the depth).
[[nodiscard]] double StoneSignedDistance(const Stone& stone, const Eigen::Vector3d& p);

/// min over the terrain's stones of the signed distance of the capsule a-b (radius) to the
/// stone (the smallest signed distance of a point of the segment, minus radius), or `cap` if
/// every stone is farther than that. The signed distance of a convex set is convex along the
/// segment, so its minimum is found by golden-section search (to 1e-4 of the segment).
[[nodiscard]] double CapsuleClearance(const Terrain& terrain, const Eigen::Vector3d& a,
                                      const Eigen::Vector3d& b, double radius, double cap = 1.0);

/// Clearances (m, capped at `cap`) of one leg's parts at the configuration of the last
/// ForwardKinematics(model, data, ...).
struct LegClearance {
  double upper_leg = 0.0;
  double lower_leg = 0.0;
  double foot = 0.0;  ///< the foot sphere (0 when it stands on a stone)
  [[nodiscard]] double legs() const { return upper_leg < lower_leg ? upper_leg : lower_leg; }
};
/// @pre ForwardKinematics() ran on `data`.
[[nodiscard]] LegClearance ComputeLegClearance(const Model& model, const Data& data,
                                        const LegShapes& shapes, Leg leg, const Terrain& terrain,
                                        double cap = 1.0);

}  // namespace spot_kinematics
