// Settings of the kinematic controller: every argument of ismpc/fmus/kinematics/controller.py's
// KinematicController.__init__ but the robot model (controller.hpp's KinematicRobot). Optional
// parts are std::optional: absent, the feature is off, as None is in Python. Units in the names.
// ismpc.fmus.kinematics.native_core.native_params gives these fields by name as JSON.
#pragma once

#include <optional>
#include <string>

#include "ismpc/common/terrain.hpp"
#include "ismpc/kinematics/whole_body_ik.hpp"

namespace ismpc::kinematics {

// Ground under a swing sole, to pass risers above the higher tread (clearance.py's SoleClearance).
struct SoleClearanceParams {
  Terrain terrain;            // patches and ramps (overhangs are not ground)
  double foot_length_m = 0;   // sole rectangle
  double foot_width_m = 0;
  double margin_m = 0.02;     // height kept above a riser
};

// Chest lean of a crouch (crouch.py): 0 at or above start_m, max_rad at or below full_m of the
// plan's reference CoM height, linear in between; needs start_m > full_m, max_rad >= 0.
struct CrouchLean {
  double start_m = 0, full_m = 0, max_rad = 0;
};

// Arm swing of a running plan (arm_swing.py): shoulder pitch = stance angle + gain_radpm times
// the sagittal foot separation (left less right, m), reached at most at max_rate_radps.
struct ArmSwing {
  std::string left_joint, right_joint;  // shoulder pitch joints (positive: arm backward)
  double gain_radpm = 0;                // >= 0
  double max_rate_radps = 5.0;          // > 0
};

// Running stance stabiliser (stabiliser.py): CoM target offset integrating the CoP error.
struct RunStabiliser {
  double zmp_gain_per_s = 0;  // >= 0
  double leak_s = 0;          // > 0, the offset's decay time constant
  double max_offset_m = 0;    // >= 0, horizontal bound
};

struct KinematicParams {
  double delta_s = 0.01;                      // control period (> 0)
  double swing_height_m = 0.08;               // swing apex above the higher ground (>= 0)
  IkWeights weights;                          // task weights of the whole-body IK
  int iterations_per_tick = 4;                // at most this many IK iterations per step()
  double tolerance_m = 1e-5;                  // IK stops within it (m, and the same number in rad)
  std::optional<std::string> waist_frame;     // base link kept upright; none: no waist task
  std::optional<SoleClearanceParams> clearance;  // none: level ground assumed under swings
  std::optional<double> toe_off_foot_length_m;   // heel lift before a step down; none: feet flat
  std::optional<CrouchLean> crouch_lean;         // none: the chest stays upright
  std::optional<double> crouch_heel_lift_below_m;  // heel lift in a deep crouch; none: only stepping down
  std::optional<ArmSwing> arm_swing;             // none: the IK moves every joint
  std::optional<RunStabiliser> stabiliser;       // none: no CoP feedback
  std::optional<double> heading_time_constant_s;  // > 0; none: no heading correction
  double flight_attitude_gain = 0.0;             // in [0, 1]; 0: off

  void validate() const;  // ConfigError naming the first invalid field
};

}  // namespace ismpc::kinematics
