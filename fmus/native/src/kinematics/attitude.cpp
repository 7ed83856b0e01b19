// Flight attitude feedback (attitude.hpp), as ismpc/fmus/kinematics/attitude.py.
#include "ismpc/kinematics/attitude.hpp"

#include <algorithm>
#include <cmath>

namespace ismpc::kinematics {

double base_pitch_rad(const Eigen::Vector4d& q) {
  const double x = q[0], y = q[1], z = q[2], w = q[3];
  return std::asin(std::max(-1.0, std::min(1.0, 2.0 * (w * y - z * x))));
}

FootPose turned_against_pitch(const FootPose& pose, const Eigen::Vector3d& centre_m, double error_rad) {
  const double c = std::cos(error_rad), s = std::sin(error_rad);
  const double dx = pose.x_m - centre_m[0], dz = pose.z_m - centre_m[2];
  return FootPose{centre_m[0] + c * dx - s * dz, pose.y_m, centre_m[2] + s * dx + c * dz, pose.yaw_rad,
                  pose.slope_rad + error_rad};
}

}  // namespace ismpc::kinematics
