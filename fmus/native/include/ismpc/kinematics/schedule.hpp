// Which foot is on the ground, which swings and toward which footstep, from a plan's timing: the
// C++ twin of ismpc/fmus/kinematics/schedule.py (its docstring has the rules per phase).
#pragma once

#include <limits>
#include <optional>

#include "ismpc/common/plan.hpp"
#include "ismpc/kinematics/types.hpp"

namespace ismpc::kinematics {

constexpr double kScheduleTimeToleranceS = 1e-9;  // a boundary this close after t counts as reached

// What one foot does at a given time (s); target_index: plan index of the landing footstep
// (none: no later footstep in the plan, land where it lifted off).
struct FootSchedule {
  bool in_air = false;
  double liftoff_s = 0, touchdown_s = 0;
  std::optional<int> target_index;
};

struct GaitSchedule {
  int step_index = 0;
  GaitPhase phase = GaitPhase::double_support;
  Support support = Support::both;
  FootSchedule left, right;
  double phase_end_s = std::numeric_limits<double>::infinity();  // when the current phase ends

  const FootSchedule& foot(Side side) const { return side == Side::left ? left : right; }
};

// When footstep j + 1 touches the ground, given step j.
double landing_time_s(const Footstep& step);
// Foot contacts and swings at t_s from the plan's timing.
GaitSchedule gait_schedule(const Plan& plan, double t_s);

}  // namespace ismpc::kinematics
