#include "ismpc/planner/com_height.hpp"

#include <algorithm>
#include <cstdlib>
#include <limits>

namespace ismpc::planner {

std::vector<double> overhang_caps_m(const std::vector<Footstep>& footsteps,
                                    const ElevationMap& elevation, const PlannerParams& p) {
  std::vector<double> caps;
  const double half_foot_m = 0.5 * p.foot_length_m;
  for (std::size_t j = 0; j < footsteps.size(); ++j) {
    const Footstep& f = footsteps[j];
    const Footstep& nxt = j + 1 < footsteps.size() ? footsteps[j + 1] : f;
    const auto bottom = elevation.overhang_bottom_m(
        std::min(f.x_m, nxt.x_m) - half_foot_m, std::max(f.x_m, nxt.x_m) + half_foot_m,
        std::min(f.y_m, nxt.y_m), std::max(f.y_m, nxt.y_m));
    caps.push_back(bottom ? *bottom - std::max(f.z_m, nxt.z_m) - p.head_clearance_m
                          : std::numeric_limits<double>::infinity());
  }
  return caps;
}

std::vector<double> com_heights_m(const std::vector<Footstep>& footsteps,
                                  const std::vector<double>& nominal_m,
                                  const ElevationMap& elevation, const PlannerParams& p) {
  const std::vector<double> caps = overhang_caps_m(footsteps, elevation, p);
  const long n = p.overhang_margin_steps, count = static_cast<long>(caps.size());
  std::vector<double> heights;
  for (long j = 0; j < static_cast<long>(nominal_m.size()); ++j) {
    const double h_m = nominal_m[j];
    double bound_m = h_m;
    for (long k = std::max(0L, j - n); k < std::min(count, j + n + 1); ++k) {
      const double cap_m = std::max(p.min_com_height_m, caps[k]);
      if (cap_m < h_m)
        bound_m = std::min(bound_m, cap_m + static_cast<double>(std::labs(j - k)) /
                                                static_cast<double>(n + 1) * (h_m - cap_m));
    }
    heights.push_back(bound_m);
  }
  return heights;
}

}  // namespace ismpc::planner
