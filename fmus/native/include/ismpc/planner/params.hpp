// Parameters of the velocity-driven footstep planner (paper section 6); the C++ twin of
// ismpc/fmus/planner/params.py. Times in s, lengths in m.
#pragma once

#include <limits>
#include <string>

#include "ismpc/common/plan.hpp"

namespace ismpc::planner {

struct PlannerParams {
  double alpha = 0;         // Delta L = alpha Delta T (m/s)
  double T_bar_s = 0;       // cruise step duration
  double L_bar_m = 0;       // cruise step length
  double L_max_m = 0;       // walk/run threshold on the step length
  double foot_distance_m = 0;
  double foot_length_m = 0;
  double foot_width_m = 0;
  double com_height_m = 0;
  double head_clearance_m = 0;
  double min_com_height_m = 0;
  double double_support_fraction = 0.25;
  double initial_double_support_s = 1.0;
  double preview_horizon_s = 2.0;
  int overhang_margin_steps = 2;
  Side first_support_side = Side::right;
  double time_quantum_s = 0.0;
  double max_step_height_m = std::numeric_limits<double>::infinity();
  double friction_coefficient = std::numeric_limits<double>::infinity();
  // fastest change of the commanded horizontal velocity the plan follows (m/s^2; 0: no limit)
  double max_command_accel_mps2 = 0.0;

  double v_bar_mps() const { return L_bar_m / T_bar_s; }  // cruise speed L_bar / T_bar

  // ConfigError naming the first invalid field (the messages of params.py).
  void validate() const;
};

}  // namespace ismpc::planner
