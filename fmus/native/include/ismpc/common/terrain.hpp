// Terrain shared by the planner, the MPC and the plant (ismpc/fmus/common/terrain.py).
// Lengths in m, world frame, z up; patches and ramps are axis-aligned rectangles, ramps rise
// along +x.
#pragma once

#include <array>
#include <optional>
#include <vector>

namespace ismpc {

using Interval = std::array<double, 2>;  // (min, max)

struct Patch {  // horizontal ground patch: the top face of a box at height z_m
  Interval x_m, y_m;
  double z_m;
};

struct Ramp {  // tilted rectangle: height z_m at x_m[0], rising along +x by slope_deg
  Interval x_m, y_m;
  double z_m, slope_deg;
};

struct Overhang {  // box above the path, z_m = (bottom, top)
  Interval x_m, y_m, z_m;
};

struct Terrain {  // no patches: flat ground at z = 0 (ramps lie on it)
  std::vector<Patch> patches;
  std::vector<Ramp> ramps;
  std::vector<Overhang> overhangs;
};

// Height of the highest ground surface at (x, y); none where there is no ground.
std::optional<double> ground_height_m(const Terrain& terrain, double x_m, double y_m);

}  // namespace ismpc
