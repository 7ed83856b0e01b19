// Swing foot trajectories: quintics from lift-off to the (adapted) landing footstep, re-planned
// C2 when the target moves. The C++ twin of ismpc/fmus/kinematics/swing.py (its docstring has the
// apex, the clearance window and the running swing's toe-down).
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <optional>
#include <vector>

#include "ismpc/kinematics/clearance.hpp"
#include "ismpc/kinematics/types.hpp"

namespace ismpc::kinematics {

using Vector5d = Eigen::Matrix<double, 5, 1>;  // (x, y, z, yaw, slope) and their rates

Vector5d pose_array(const FootPose& pose);
FootPose pose_of(const Vector5d& values);

// Value, first and second time derivative (units of the value per s, s^2).
struct AxisSample {
  double p = 0, v = 0, a = 0;
};

// Polynomial sum_k c_k tau^k in tau = (t - t0_s) / (t1_s - t0_s), held constant outside [t0, t1].
struct Quintic {
  double t0_s = 0, t1_s = 0;
  std::array<double, 6> coeffs{};
  AxisSample sample(double t_s) const;
};

// Quintic from (p, v, a) at t0_s to (p, v, a) at t1_s; a non-positive duration gives a constant.
Quintic quintic(double t0_s, double t1_s, const AxisSample& start, const AxisSample& end = {});

// Quintics one after the other (one part: a single quintic).
struct Piecewise {
  std::vector<Quintic> parts;
  AxisSample sample(double t_s) const;
};

struct SwingSample {
  FootPose pose;
  Vector5d velocity;      // m/s, m/s, m/s, rad/s, rad/s
  Vector5d acceleration;  // m/s^2, ..., rad/s^2
};

// State of one swing: the polynomials, the target and the timing (s).
struct SwingTrajectory {
  double liftoff_s = 0, apex_s = 0, touchdown_s = 0;
  double apex_height_m = 0;
  double liftoff_z_m = 0;  // ground height the foot left (m)
  double apex_z_m = 0;
  FootPose target;
  std::array<Piecewise, 4> axes;  // x, y, yaw, slope over the remaining swing
  Quintic rise;                   // z up to the apex
  Quintic fall;                   // z from the apex to the target
  double move_start_s = -INFINITY, move_end_s = INFINITY;  // horizontal motion window
  const SoleClearance* clearance = nullptr;                // not owned; none: level ground
  double landing_velocity_z_mps = 0;  // vertical velocity at touchdown (<= 0)
  double liftoff_slope_rad = 0;       // the ground's slope the foot left
  double toe_down_rad = 0;            // a running swing's toe-down pitch (0: none)

  SwingSample sample(double t_s) const;  // held at the ends outside the swing
};

// Swing from a foot on the ground at liftoff_s to target at touchdown_s (PlanError on an
// invalid timing or height; swing.py's plan_swing documents the vertical velocities).
SwingTrajectory plan_swing(const FootPose& liftoff, const FootPose& target, double liftoff_s, double touchdown_s,
                           double apex_height_m, const SoleClearance* clearance = nullptr,
                           double liftoff_velocity_z_mps = 0.0, double landing_velocity_z_mps = 0.0,
                           double toe_down_rad = 0.0);
// Re-plan from the state at t_s to a new target (and touchdown time), C2 at t_s.
SwingTrajectory retarget_swing(const SwingTrajectory& trajectory, double t_s, const FootPose& target,
                               std::optional<double> touchdown_s = std::nullopt);

}  // namespace ismpc::kinematics
