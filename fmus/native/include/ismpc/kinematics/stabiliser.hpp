// Running stance stabiliser: measured CoP feedback on the IK's CoM reference
// (ismpc/fmus/kinematics/stabiliser.py has the law and when the controller feeds it).
#pragma once

#include <Eigen/Dense>
#include <optional>

#include "ismpc/kinematics/params.hpp"
#include "ismpc/kinematics/types.hpp"

namespace ismpc::kinematics {

void validate(const RunStabiliser& stabiliser);  // ConfigError naming the bound broken
// d offset / dt (m/s, horizontal); without feedback, or a NaN CoP or ZMP, the offset decays.
Eigen::Vector2d offset_rate(const RunStabiliser& s, const Eigen::Vector2d& offset_m,
                            const std::optional<SupportFeedback>& feedback);
// The offset after delta_s (m, horizontal), bounded by max_offset_m.
Eigen::Vector2d offset_step(const RunStabiliser& s, const Eigen::Vector2d& offset_m,
                            const std::optional<SupportFeedback>& feedback, double delta_s);

}  // namespace ismpc::kinematics
