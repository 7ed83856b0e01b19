// Terrain the robot cannot take, found before it steps there (ismpc/fmus/planner/reach.py has
// the rules: riser, overhang, ramp, gap).
#pragma once

#include <limits>
#include <optional>
#include <string>

#include "ismpc/common/plan.hpp"
#include "ismpc/planner/elevation.hpp"
#include "ismpc/planner/params.hpp"

namespace ismpc::planner {

// The planner FMU's terrain_stop codes.
enum class StopKind { none = 0, riser = 1, overhang = 2, ramp = 3, gap = 4 };

// Where and why the planner refused a footstep: value and limit are the riser height against
// max_step_height_m (m), the CoM room under the overhang against min_com_height_m (m), the
// ramp slope against atan(friction) (deg); NaN for a gap.
struct TerrainStop {
  StopKind kind = StopKind::none;
  double x_m = 0, y_m = 0;
  double value = std::numeric_limits<double>::quiet_NaN();
  double limit = std::numeric_limits<double>::quiet_NaN();
};

// Why the footstep after prev may not go to (x, y, yaw); none when it may (or when its foot
// does not fit one surface: the caller's fitting handles that).
std::optional<TerrainStop> footstep_stop(const Footstep& prev, double x_m, double y_m,
                                         double yaw_rad, const ElevationMap& elevation,
                                         const PlannerParams& params);

// The first point from target toward back where the foot fits one surface and is not refused,
// sampled every resolution_m; back when none is.
Point last_admissible_m(const Footstep& prev, const Point& target, const Point& back,
                        double yaw_rad, const ElevationMap& elevation, const PlannerParams& params,
                        double resolution_m = 0.005);

}  // namespace ismpc::planner
