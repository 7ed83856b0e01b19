// Views of a plan at a time: the current step, the feet on the ground, the preview window
// (ismpc/fmus/planner/window.py).
#pragma once

#include <functional>
#include <vector>

#include "ismpc/common/plan.hpp"

namespace ismpc::planner {

// Index of the step under way at t_s: the last footstep with start_s <= t_s. A final stand (a
// stance ending the plan, transition_s = 0) lasts for ever; PlanError past any other plan's end.
std::size_t current_index(const Plan& plan, double t_s);
// The footsteps on the ground at t_s: the current support, plus the next one during a walking
// double support.
std::vector<Footstep> support_at(const Plan& plan, double t_s);
// The footsteps from the current support on that cover [t_s, t_s + horizon_s], and the one after
// them; a final stand is stretched to reach the end.
Plan window(const Plan& plan, double t_s, double horizon_s);

// Maps the support footsteps to where they landed.
using MoveFeet = std::function<std::vector<Footstep>(const std::vector<Footstep>&)>;
// The plan with its support at t_s mapped by move_support, every other footstep unchanged.
Plan with_support_moved(const Plan& plan, double t_s, const MoveFeet& move_support);

}  // namespace ismpc::planner
