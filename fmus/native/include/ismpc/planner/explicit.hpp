// Explicit footstep lists (scenario `footsteps`) turned into a plan, with z from the terrain
// (ismpc/fmus/planner/explicit.py has the plan's shape: stance, first support foot, the listed
// footsteps, a final stand at the midpoint of the last two).
#pragma once

#include <optional>
#include <vector>

#include "ismpc/common/plan.hpp"
#include "ismpc/common/terrain.hpp"
#include "ismpc/planner/params.hpp"
#include "ismpc/planner/stance.hpp"

namespace ismpc::planner {

// One listed footstep; lengths in m, times in s.
struct FootstepSpec {
  double x_m = 0, y_m = 0, single_support_s = 0, transition_s = 0;
  Mode mode = Mode::walk;
  double yaw_rad = 0;
  std::optional<double> com_height_m;
};

// PlanError naming footsteps[index] when a spec's timing or CoM height is invalid.
void validate_spec(const FootstepSpec& spec, std::size_t index);

// The whole plan of an explicit footstep list, starting from standing at t_s.
Plan explicit_plan(const std::vector<FootstepSpec>& specs, const StartFeet& start,
                   const Terrain& terrain, const PlannerParams& params, double t_s = 0.0);

}  // namespace ismpc::planner
