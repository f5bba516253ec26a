#include "spot_wbc/rotation.h"

#include <algorithm>
#include <cmath>

namespace spot_wbc {

Eigen::Vector3d RotationLog(const Eigen::Matrix3d& r) {
  const Eigen::AngleAxisd aa(r);
  return aa.angle() * aa.axis();
}

Eigen::Matrix3d YawRotation(double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

}  // namespace spot_wbc
