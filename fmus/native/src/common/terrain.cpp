#include "ismpc/common/terrain.hpp"

#include <algorithm>
#include <cmath>

namespace ismpc {

std::optional<double> ground_height_m(const Terrain& terrain, double x_m, double y_m) {
  constexpr double kPi = 3.14159265358979323846;
  std::optional<double> top;
  const auto raise = [&top](double z_m) { top = top ? std::max(*top, z_m) : z_m; };
  if (terrain.patches.empty()) raise(0.0);
  const auto inside = [x_m, y_m](const Interval& x, const Interval& y) {
    return x[0] <= x_m && x_m <= x[1] && y[0] <= y_m && y_m <= y[1];
  };
  for (const Patch& p : terrain.patches)
    if (inside(p.x_m, p.y_m)) raise(p.z_m);
  for (const Ramp& r : terrain.ramps)
    if (inside(r.x_m, r.y_m)) raise(r.z_m + (x_m - r.x_m[0]) * std::tan(r.slope_deg * (kPi / 180.0)));
  return top;
}

}  // namespace ismpc
