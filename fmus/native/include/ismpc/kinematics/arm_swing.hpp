// Arm swing in running: each shoulder swings opposite to its own leg, at the gait's frequency
// (ismpc/fmus/kinematics/arm_swing.py; paper section 7.2).
#pragma once

#include <utility>

#include "ismpc/kinematics/params.hpp"
#include "ismpc/kinematics/types.hpp"

namespace ismpc::kinematics {

void validate(const ArmSwing& arms);  // ConfigError unless gain_radpm >= 0 and max_rate_radps > 0
// (left, right) shoulder pitch offsets from the stance angles (rad) for these soles.
std::pair<double, double> arm_offsets_rad(const ArmSwing& arms, const FootPose& left, const FootPose& right);
// current_rad moved toward wanted_rad by at most max_rate_radps * delta_s.
double arm_toward(const ArmSwing& arms, double current_rad, double wanted_rad, double delta_s);

}  // namespace ismpc::kinematics
