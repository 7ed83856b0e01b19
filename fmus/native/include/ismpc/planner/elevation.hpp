// Elevation map of a world of stairs with ramps: ground surfaces, footprints, regions of
// eq. (14). The C++ twin of ismpc/fmus/planner/elevation.py (its docstring has the rules).
#pragma once

#include <array>
#include <optional>
#include <utility>
#include <vector>

#include "ismpc/common/plan.hpp"
#include "ismpc/common/terrain.hpp"

namespace ismpc::planner {

using Point = std::array<double, 2>;           // (x, y), world frame (m)
using FootSize = std::array<double, 2>;        // (length along the foot's x, width along its y)
using Corners = std::array<Point, 4>;

// A ground surface: height z_m at x_m[0], rising along +x by slope_rad (0: a patch).
struct Surface {
  Interval x_m, y_m;
  double z_m = 0, slope_rad = 0;

  bool bounded() const;
  bool contains(double x_m, double y_m) const;
  double height_at_m(double x_m) const;
};

// Half extents (x, y) of the axis-aligned box around a foot rectangle rotated by yaw_rad.
Point footprint_half_extents_m(double yaw_rad, const FootSize& foot_size_m);
// The 4 corners of a foot rectangle centred at (x, y) with yaw.
Corners footprint_corners_m(double x_m, double y_m, double yaw_rad, const FootSize& foot_size_m);

class ElevationMap {
 public:
  explicit ElevationMap(const Terrain& terrain = Terrain{});

  // The highest surface containing (x, y); none off the map.
  const Surface* surface_at(double x_m, double y_m) const;
  // Ground height (m) at (x, y); PlanError off the map.
  double height_at_m(double x_m, double y_m) const;
  // Pitch of the ground at (x, y) (0 on patches and off the map).
  double slope_at_rad(double x_m, double y_m) const;

  // The surface that wholly holds the foot rectangle (and is the ground under all of it).
  const Surface* footprint_surface(double x_m, double y_m, double yaw_rad,
                                   const FootSize& foot_size_m) const;
  bool fits(double x_m, double y_m, double yaw_rad, const FootSize& foot_size_m) const;
  // The first point from (x, y) toward toward_xy_m where the foot fits (section 6); none.
  std::optional<Point> fit_toward(double x_m, double y_m, double yaw_rad, const Point& toward_xy_m,
                                  const FootSize& foot_size_m) const;
  // Region of eq. (14): the footstep's surface shrunk by the footprint; none when unbounded.
  std::optional<Region> footstep_region(double x_m, double y_m, double yaw_rad,
                                        const FootSize& foot_size_m) const;
  // Lowest bottom (m) of the overhangs over the box; none if none.
  std::optional<double> overhang_bottom_m(double x_min_m, double x_max_m, double y_min_m,
                                          double y_max_m) const;

  const std::vector<Surface>& surfaces() const { return surfaces_; }
  const std::vector<Overhang>& overhangs() const { return overhangs_; }

 private:
  double top_height_m(double x_m, double y_m) const;

  std::vector<Surface> surfaces_;
  std::vector<Overhang> overhangs_;
};

}  // namespace ismpc::planner
