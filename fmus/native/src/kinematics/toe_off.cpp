// Heel lift of the rear foot (toe_off.hpp), as ismpc/fmus/kinematics/toe_off.py.
#include "ismpc/kinematics/toe_off.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ismpc::kinematics {

double heel_lift_rad(double t_s, double start_s, double end_s, double max_rad) {
  if (end_s <= start_s) return t_s >= end_s ? max_rad : 0.0;
  const double u = std::min(std::max((t_s - start_s) / (end_s - start_s), 0.0), 1.0);
  return max_rad * u * u * (3.0 - 2.0 * u);
}

FootPose pivot_on_toe(const FootPose& pose, double lift_rad, double foot_length_m) {
  const Eigen::Vector3d half(0.5 * foot_length_m, 0.0, 0.0);
  const Eigen::Vector3d toe = Eigen::Vector3d(pose.x_m, pose.y_m, pose.z_m) +
                              sole_rotation(pose.yaw_rad, pose.slope_rad) * half;
  const double slope_rad = pose.slope_rad - lift_rad;
  const Eigen::Vector3d centre = toe - sole_rotation(pose.yaw_rad, slope_rad) * half;
  return FootPose{centre[0], centre[1], centre[2], pose.yaw_rad, slope_rad};
}

std::pair<FootPose, Vector5d> heel_lift_motion(const FootPose& pose, double t_s, double start_s, double end_s,
                                               double foot_length_m, double max_rad) {
  const FootPose lifted = pivot_on_toe(pose, heel_lift_rad(t_s, start_s, end_s, max_rad), foot_length_m);
  if (end_s <= start_s || !(start_s < t_s && t_s < end_s)) return {lifted, Vector5d::Zero()};
  constexpr double dt_s = 1e-5;
  const FootPose ahead = pivot_on_toe(pose, heel_lift_rad(t_s + dt_s, start_s, end_s, max_rad), foot_length_m);
  return {lifted, (pose_array(ahead) - pose_array(lifted)) / dt_s};
}

std::optional<double> heel_lift_start_s(const FootPose& rear, double front_x_m, double front_y_m, double start_s,
                                        double end_s, double foot_length_m) {
  const double ahead_m =
      (front_x_m - rear.x_m) * std::cos(rear.yaw_rad) + (front_y_m - rear.y_m) * std::sin(rear.yaw_rad);
  const double fraction = ahead_m > 0.0 ? 0.5 * foot_length_m / ahead_m : std::numeric_limits<double>::infinity();
  if (!(fraction < 1.0) || end_s <= start_s) return std::nullopt;
  return start_s + fraction * (end_s - start_s);
}

bool steps_down(double from_z_m, double to_z_m) { return from_z_m - to_z_m > kStepDownMinM && std::isfinite(to_z_m); }

bool crouched(double rear_z_m, double com_z_m, double below_m) { return com_z_m - rear_z_m < below_m; }

}  // namespace ismpc::kinematics
