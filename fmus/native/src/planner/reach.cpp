#include "ismpc/planner/reach.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "ismpc/planner/stance.hpp"

namespace ismpc::planner {

namespace {

constexpr double kTolM = 1e-9;
constexpr double kPi = 3.14159265358979323846;

// Ground heights around a foot, up to half a foot length ahead of and behind it: with the knees
// bent the shin reaches past the toe, so a foot flush with a wall puts the shin on it.
std::vector<double> tops_around_m(double x, double y, double yaw, const ElevationMap& elevation,
                                  const PlannerParams& p) {
  const Corners c = footprint_corners_m(x, y, yaw, {2.0 * p.foot_length_m, p.foot_width_m});
  const Point points[6] = {c[0], c[1], c[2], c[3],
                           {0.5 * (c[0][0] + c[1][0]), 0.5 * (c[0][1] + c[1][1])},
                           {0.5 * (c[2][0] + c[3][0]), 0.5 * (c[2][1] + c[3][1])}};
  std::vector<double> tops;
  for (const Point& q : points)
    if (const Surface* s = elevation.surface_at(q[0], q[1])) tops.push_back(s->height_at_m(q[0]));
  return tops;
}

}  // namespace

std::optional<TerrainStop> footstep_stop(const Footstep& prev, double x, double y, double yaw,
                                         const ElevationMap& elevation, const PlannerParams& p) {
  const Surface* surface = elevation.footprint_surface(x, y, yaw, foot_size_m(p));
  if (surface == nullptr) return std::nullopt;
  const double z = surface->height_at_m(x);
  double rise_m = 0.0;
  for (double top : tops_around_m(x, y, yaw, elevation, p)) rise_m = std::max(rise_m, std::abs(top - z));
  rise_m = std::max(rise_m, std::abs(z - prev.z_m));
  if (rise_m > p.max_step_height_m + kTolM)
    return TerrainStop{StopKind::riser, x, y, rise_m, p.max_step_height_m};
  const double max_slope_rad = std::atan(p.friction_coefficient);
  if (std::abs(surface->slope_rad) > max_slope_rad + 1e-12)
    return TerrainStop{StopKind::ramp, x, y, std::abs(surface->slope_rad) * (180.0 / kPi),
                       max_slope_rad * (180.0 / kPi)};
  // the body reaches about a foot length ahead of and behind the feet (trunk, arms, knees): an
  // overhang there must leave the lowest crouch room above the ground under it
  const double box[4] = {std::min(prev.x_m, x) - p.foot_length_m, std::max(prev.x_m, x) + p.foot_length_m,
                         std::min(prev.y_m, y) - p.foot_width_m, std::max(prev.y_m, y) + p.foot_width_m};
  for (const Overhang& o : elevation.overhangs()) {
    if (o.x_m[0] > box[1] || o.x_m[1] < box[0] || o.y_m[0] > box[3] || o.y_m[1] < box[2]) continue;
    // the ground under the part of the overhang the body reaches (the footsteps' where none)
    const double gx = std::min({std::max({0.5 * (o.x_m[0] + o.x_m[1]), box[0], o.x_m[0]}), box[1], o.x_m[1]});
    const double gy = std::min({std::max({0.5 * (o.y_m[0] + o.y_m[1]), box[2], o.y_m[0]}), box[3], o.y_m[1]});
    const Surface* under = elevation.surface_at(gx, gy);
    const double ground_m = under != nullptr ? under->height_at_m(gx) : std::max(z, prev.z_m);
    const double room_m = o.z_m[0] - ground_m - p.head_clearance_m;  // as com_height caps it
    if (room_m < p.min_com_height_m - kTolM)
      return TerrainStop{StopKind::overhang, x, y, room_m, p.min_com_height_m};
  }
  return std::nullopt;
}

Point last_admissible_m(const Footstep& prev, const Point& target, const Point& back, double yaw,
                        const ElevationMap& elevation, const PlannerParams& p, double resolution_m) {
  const double dx = back[0] - target[0], dy = back[1] - target[1];
  const long n = std::max(1L, static_cast<long>(std::ceil(std::hypot(dx, dy) / resolution_m)));
  for (long i = 1; i < n; ++i) {
    const double x = target[0] + dx * static_cast<double>(i) / static_cast<double>(n);
    const double y = target[1] + dy * static_cast<double>(i) / static_cast<double>(n);
    if (elevation.fits(x, y, yaw, foot_size_m(p)) && !footstep_stop(prev, x, y, yaw, elevation, p))
      return {x, y};
  }
  return back;
}

}  // namespace ismpc::planner
