// Standing start, stance footsteps and step timing (ismpc/fmus/planner/stance.py,
// step_timing.py): a stance (side both) at (x, y) with yaw stands for the two feet at
// (x, y) +/- foot_distance / 2 along the heading's left axis.
#pragma once

#include "ismpc/common/plan.hpp"
#include "ismpc/planner/elevation.hpp"
#include "ismpc/planner/params.hpp"

namespace ismpc::planner {

struct StartFeet {  // the midpoint of the feet at the start (m) and the heading (rad)
  double x_m = 0, y_m = 0, yaw_rad = 0;
};

double side_sign(Side side);  // +1 left, -1 right, 0 stance
Side other_side(Side side);
FootSize foot_size_m(const PlannerParams& params);
Point foot_of_centre_m(double x_m, double y_m, double yaw_rad, Side side, double foot_distance_m);
Point centre_of_foot_m(double x_m, double y_m, double yaw_rad, Side side, double foot_distance_m);

// The first footstep of a plan from standing, at the feet midpoint, starting at t_s.
Footstep stance_footstep(double t_s, const StartFeet& start, const ElevationMap& elevation,
                         const PlannerParams& params, double com_height_m);
// Footstep of the foot `side` of a stance, where it stands, with the given step timing.
Footstep foot_footstep(const Footstep& stance, Side side, const ElevationMap& elevation,
                       const PlannerParams& params, double start_s, double single_support_s,
                       double transition_s, Mode mode, double com_height_m);

// One step for a commanded speed: T = T_bar (alpha + v_bar) / (alpha + v), L = v T (section 6).
struct StepTiming {
  double duration_s, length_m, single_support_s, transition_s;
  Mode mode;  // run when L > L_max
};
StepTiming step_timing(double speed_mps, const PlannerParams& params);

}  // namespace ismpc::planner
