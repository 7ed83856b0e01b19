// The running arm swing (arm_swing.hpp), as ismpc/fmus/kinematics/arm_swing.py.
#include "ismpc/kinematics/arm_swing.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "ismpc/common/plan.hpp"

namespace ismpc::kinematics {

void validate(const ArmSwing& arms) {
  if (!(arms.gain_radpm >= 0.0 && arms.max_rate_radps > 0.0))
    throw ConfigError("arm swing needs gain_radpm >= 0 and max_rate_radps > 0, got gain_radpm = " +
                      std::to_string(arms.gain_radpm) + ", max_rate_radps = " + std::to_string(arms.max_rate_radps));
}

std::pair<double, double> arm_offsets_rad(const ArmSwing& arms, const FootPose& left, const FootPose& right) {
  const double heading = std::atan2(std::sin(left.yaw_rad) + std::sin(right.yaw_rad),
                                    std::cos(left.yaw_rad) + std::cos(right.yaw_rad));
  const double ahead_m = (left.x_m - right.x_m) * std::cos(heading) + (left.y_m - right.y_m) * std::sin(heading);
  return {arms.gain_radpm * ahead_m, -arms.gain_radpm * ahead_m};
}

double arm_toward(const ArmSwing& arms, double current_rad, double wanted_rad, double delta_s) {
  const double limit = arms.max_rate_radps * delta_s;
  return current_rad + std::min(std::max(wanted_rad - current_rad, -limit), limit);
}

}  // namespace ismpc::kinematics
