// Heading correction: the yaw and the drift of the robot from the plan, taken out of the IK's
// world. The C++ twin of ismpc/fmus/kinematics/heading.py (its docstring has the map and the
// filter).
#pragma once

#include <Eigen/Dense>
#include <optional>

#include "ismpc/kinematics/types.hpp"

namespace ismpc::kinematics {

// Map from the plan's world to the IK's: a rotation by -yaw_rad taking pivot_plan_m (plan world,
// x y) to pivot_ik_m (IK world). The default is the identity.
struct HeadingCorrection {
  double yaw_rad = 0;
  Eigen::Vector2d pivot_plan_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d pivot_ik_m = Eigen::Vector2d::Zero();

  bool is_identity() const { return yaw_rad == 0.0 && pivot_plan_m == pivot_ik_m; }
  Eigen::Vector3d point(const Eigen::Vector3d& p) const;   // plan-world point in the IK's world (z kept)
  Eigen::Vector3d vector(const Eigen::Vector3d& v) const;  // plan-world vector in the IK's world
  FootPose pose(const FootPose& pose) const;               // plan-world sole pose in the IK's world
  Eigen::Vector2d inverse_point(const Eigen::Vector2d& p_ik) const;  // IK-world x, y in the plan's world
  // The correction after dt_s of filtering toward the measured rotation of the robot from the
  // IK's world, pivoting about the stance foot's IK position; with stance_measured_m (plan world)
  // the stance foot is also filtered toward being there.
  HeadingCorrection toward(double measured_yaw_error_rad, const Eigen::Vector2d& stance_ik_m, double dt_s,
                           double time_constant_s,
                           const std::optional<Eigen::Vector2d>& stance_measured_m = std::nullopt) const;
};

}  // namespace ismpc::kinematics
