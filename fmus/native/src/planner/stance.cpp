#include "ismpc/planner/stance.hpp"

#include <algorithm>
#include <cmath>

namespace ismpc::planner {

double side_sign(Side side) {
  return side == Side::left ? 1.0 : side == Side::right ? -1.0 : 0.0;
}

Side other_side(Side side) { return side == Side::right ? Side::left : Side::right; }

FootSize foot_size_m(const PlannerParams& p) { return {p.foot_length_m, p.foot_width_m}; }

Point foot_of_centre_m(double x, double y, double yaw, Side side, double foot_distance_m) {
  const double offset = 0.5 * side_sign(side) * foot_distance_m;
  return {x - offset * std::sin(yaw), y + offset * std::cos(yaw)};
}

Point centre_of_foot_m(double x, double y, double yaw, Side side, double foot_distance_m) {
  const double offset = 0.5 * side_sign(side) * foot_distance_m;
  return {x + offset * std::sin(yaw), y - offset * std::cos(yaw)};
}

Footstep stance_footstep(double t_s, const StartFeet& start, const ElevationMap& elevation,
                         const PlannerParams& p, double com_height_m) {
  const Point l = foot_of_centre_m(start.x_m, start.y_m, start.yaw_rad, Side::left, p.foot_distance_m);
  const Point r = foot_of_centre_m(start.x_m, start.y_m, start.yaw_rad, Side::right, p.foot_distance_m);
  Footstep f;
  f.x_m = start.x_m;
  f.y_m = start.y_m;
  f.z_m = 0.5 * (elevation.height_at_m(l[0], l[1]) + elevation.height_at_m(r[0], r[1]));
  f.yaw_rad = start.yaw_rad;
  f.start_s = t_s;
  f.single_support_s = 0.0;
  f.transition_s = p.initial_double_support_s;
  f.mode = Mode::walk;
  f.com_height_m = com_height_m;
  f.side = Side::both;
  f.region = elevation.footstep_region(start.x_m, start.y_m, start.yaw_rad, foot_size_m(p));
  f.slope_rad = elevation.slope_at_rad(start.x_m, start.y_m);
  return f;
}

Footstep foot_footstep(const Footstep& stance, Side side, const ElevationMap& elevation,
                       const PlannerParams& p, double start_s, double single_support_s,
                       double transition_s, Mode mode, double com_height_m) {
  const Point xy = foot_of_centre_m(stance.x_m, stance.y_m, stance.yaw_rad, side, p.foot_distance_m);
  Footstep f;
  f.x_m = xy[0];
  f.y_m = xy[1];
  f.z_m = elevation.height_at_m(xy[0], xy[1]);
  f.yaw_rad = stance.yaw_rad;
  f.start_s = start_s;
  f.single_support_s = single_support_s;
  f.transition_s = transition_s;
  f.mode = mode;
  f.com_height_m = com_height_m;
  f.side = side;
  f.region = elevation.footstep_region(xy[0], xy[1], stance.yaw_rad, foot_size_m(p));
  f.slope_rad = elevation.slope_at_rad(xy[0], xy[1]);
  return f;
}

StepTiming step_timing(double speed_mps, const PlannerParams& p) {
  const double v = std::abs(speed_mps);
  double duration_s = p.T_bar_s * (p.alpha + p.v_bar_mps()) / (p.alpha + v);
  const double q = p.time_quantum_s;
  // rounding half to even, as Python's round()
  if (q > 0) duration_s = std::max(2.0, std::nearbyint(duration_s / q)) * q;
  double transition_s = p.double_support_fraction * duration_s;  // 20-40 % of the step
  if (q > 0)
    transition_s =
        std::min(std::max(1.0, std::nearbyint(transition_s / q)), std::nearbyint(duration_s / q) - 1) * q;
  const double length_m = v * duration_s;  // L = v T
  return {duration_s, length_m, duration_s - transition_s, transition_s,
          length_m > p.L_max_m ? Mode::run : Mode::walk};
}

}  // namespace ismpc::planner
