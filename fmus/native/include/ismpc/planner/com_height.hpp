// Reference CoM height per step, lowered under overhangs (paper sections 6 and 7.3;
// ismpc/fmus/planner/com_height.py has the rule).
#pragma once

#include <vector>

#include "ismpc/common/plan.hpp"
#include "ismpc/planner/elevation.hpp"
#include "ismpc/planner/params.hpp"

namespace ismpc::planner {

// Highest admissible h (m) of each step from the overhangs over its path (inf: none).
std::vector<double> overhang_caps_m(const std::vector<Footstep>& footsteps,
                                    const ElevationMap& elevation, const PlannerParams& params);
// The nominal h of each step, lowered under overhangs and blended over overhang_margin_steps.
std::vector<double> com_heights_m(const std::vector<Footstep>& footsteps,
                                  const std::vector<double>& nominal_m,
                                  const ElevationMap& elevation, const PlannerParams& params);

}  // namespace ismpc::planner
