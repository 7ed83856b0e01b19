// Validation of the kinematic controller's settings (params.hpp): the checks of
// ismpc/fmus/kinematics/controller.py's KinematicController and of its parts' dataclasses.
#include "ismpc/kinematics/params.hpp"

#include <string>

#include "ismpc/common/plan.hpp"
#include "ismpc/kinematics/arm_swing.hpp"
#include "ismpc/kinematics/crouch.hpp"
#include "ismpc/kinematics/stabiliser.hpp"

namespace ismpc::kinematics {

void KinematicParams::validate() const {
  if (!(delta_s > 0.0))
    throw ConfigError("delta_s = " + std::to_string(delta_s) + " s: the control period must be positive");
  if (swing_height_m < 0.0)
    throw ConfigError("swing_height_m = " + std::to_string(swing_height_m) + " m: give an apex height >= 0");
  if (heading_time_constant_s && !(*heading_time_constant_s > 0.0))
    throw ConfigError("heading_time_constant_s = " + std::to_string(*heading_time_constant_s) +
                      " s: give a positive time constant, or none for no heading correction");
  if (!(flight_attitude_gain >= 0.0 && flight_attitude_gain <= 1.0))
    throw ConfigError("flight_attitude_gain = " + std::to_string(flight_attitude_gain) +
                      ": give a gain in [0, 1] (0: off)");
  if (crouch_lean) kinematics::validate(*crouch_lean);
  if (arm_swing) kinematics::validate(*arm_swing);
  if (stabiliser) kinematics::validate(*stabiliser);
}

}  // namespace ismpc::kinematics
