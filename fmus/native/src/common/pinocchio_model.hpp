// A pinocchio::Model built from a robot description (robot_model.hpp's ModelDescription). Private
// to the cores that compute kinematics; only their translation units include Pinocchio
// (header-only: no Pinocchio or Boost library is linked).
#pragma once

#include <pinocchio/multibody.hpp>

#include "ismpc/estimator/robot_model.hpp"

namespace ismpc {

// joints and frames in the description's order (the indices of the Python model's); ConfigError
// names an invalid joint or frame.
pinocchio::Model build_pinocchio_model(const estimator::ModelDescription& description);

}  // namespace ismpc
