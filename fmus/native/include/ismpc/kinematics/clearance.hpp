// Riser clearance of swing feet: when a swing may move horizontally, from the terrain under the
// sole. The C++ twin of ismpc/fmus/kinematics/clearance.py (its docstring describes the ground
// profile along the path and the choice of the window).
#pragma once

#include <Eigen/Dense>
#include <array>
#include <functional>
#include <utility>
#include <vector>

#include "ismpc/kinematics/params.hpp"

namespace ismpc::kinematics {

class SoleClearance {
 public:
  explicit SoleClearance(const SoleClearanceParams& params);

  bool level() const { return level_; }  // every ground height within LEVEL_M: no riser anywhere
  // Lowest sole height (m) at the path's sample points from start to goal, (x, y, yaw) each.
  Eigen::VectorXd required_z_m(const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
                               double start_ground_z_m) const;
  // (start, end) in s of the horizontal motion from (x, y, yaw) start at t_s to goal at
  // touchdown_s; z_at(t) gives the planned sole height (m) at t.
  std::pair<double, double> move_window(double t_s, double touchdown_s, const Eigen::Vector3d& start,
                                        const Eigen::Vector3d& goal, double start_ground_z_m,
                                        const std::function<double(double)>& z_at) const;

 private:
  struct Ground {
    Eigen::VectorXd high, low, tilt;  // highest, lowest ground and largest rise within one ramp (m)
  };
  Ground ground_m(const Eigen::MatrixX3d& poses) const;

  std::array<double, 2> half_m_;  // half length, half width of the sole
  double margin_m_;
  // rows (x0, x1, y0, y1, height at x0, dz/dx): patches are level, ramps rise along +x
  std::vector<std::array<double, 6>> boxes_;
  bool plane_;  // infinite ground at z = 0 under everything (no patches)
  bool level_;
};

}  // namespace ismpc::kinematics
