// Flight attitude feedback: the sole targets turned against the body's measured pitch
// (ismpc/fmus/kinematics/attitude.py explains why).
#pragma once

#include <Eigen/Dense>

#include "ismpc/kinematics/types.hpp"

namespace ismpc::kinematics {

// Pitch of a base orientation (quaternion x, y, z, w) about world y, nose-down positive (rad).
double base_pitch_rad(const Eigen::Vector4d& quat_xyzw);
// pose turned about the world y axis through centre_m by -error_rad (its slope grows by error_rad).
FootPose turned_against_pitch(const FootPose& pose, const Eigen::Vector3d& centre_m, double error_rad);

}  // namespace ismpc::kinematics
