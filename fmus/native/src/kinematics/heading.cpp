// The heading correction (heading.hpp), as ismpc/fmus/kinematics/heading.py.
#include "ismpc/kinematics/heading.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "ismpc/common/plan.hpp"

namespace ismpc::kinematics {

namespace {

Eigen::Vector2d rotate(const Eigen::Vector2d& xy, double angle_rad) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  return {c * xy[0] - s * xy[1], s * xy[0] + c * xy[1]};
}

}  // namespace

Eigen::Vector3d HeadingCorrection::point(const Eigen::Vector3d& p) const {
  if (is_identity()) return p;
  Eigen::Vector3d out = p;
  out.head<2>() = pivot_ik_m + rotate(p.head<2>() - pivot_plan_m, -yaw_rad);
  return out;
}

Eigen::Vector3d HeadingCorrection::vector(const Eigen::Vector3d& v) const {
  if (yaw_rad == 0.0) return v;
  Eigen::Vector3d out = v;
  out.head<2>() = rotate(v.head<2>(), -yaw_rad);
  return out;
}

FootPose HeadingCorrection::pose(const FootPose& pose) const {
  if (is_identity()) return pose;
  const Eigen::Vector3d xy = point({pose.x_m, pose.y_m, 0.0});
  FootPose out = pose;
  out.x_m = xy[0];
  out.y_m = xy[1];
  out.yaw_rad = pose.yaw_rad - yaw_rad;
  return out;
}

Eigen::Vector2d HeadingCorrection::inverse_point(const Eigen::Vector2d& p_ik) const {
  return pivot_plan_m + rotate(p_ik - pivot_ik_m, yaw_rad);
}

HeadingCorrection HeadingCorrection::toward(double measured_yaw_error_rad, const Eigen::Vector2d& stance_ik_m,
                                            double dt_s, double time_constant_s,
                                            const std::optional<Eigen::Vector2d>& stance_measured_m) const {
  if (time_constant_s <= 0.0)
    throw ConfigError("heading correction time_constant_s = " + std::to_string(time_constant_s) +
                      " s: give a positive time");
  const double share = std::min(1.0, dt_s / time_constant_s);
  const double error = std::remainder(measured_yaw_error_rad - yaw_rad, 2.0 * M_PI);
  HeadingCorrection out;
  out.yaw_rad = yaw_rad + error * share;
  out.pivot_ik_m = stance_ik_m;
  out.pivot_plan_m = inverse_point(stance_ik_m);
  if (stance_measured_m) out.pivot_plan_m = out.pivot_plan_m + (*stance_measured_m - out.pivot_plan_m) * share;
  return out;
}

}  // namespace ismpc::kinematics
