// Sampling a footstep plan on the MPC grid: phases and the moving constraint (paper section
// 5.1); the C++ twin of ismpc/fmus/mpc/timeline.py (its docstring has the conventions).
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "ismpc/common/plan.hpp"

namespace ismpc::mpc {

enum PhaseCode { SINGLE = 0, DOUBLE = 1, FLIGHT = 2 };
constexpr int SIDE_LEFT = 1, SIDE_RIGHT = -1, SIDE_BOTH = 0;
constexpr double INF = 1e20;  // bound of an inactive inequality row

using Eigen::MatrixXd;
using Eigen::VectorXd;
using Eigen::VectorXi;

// Per-footstep arrays of a (padded) window.
struct WindowArrays {
  std::vector<Footstep> steps;
  VectorXd x, y, yaw_plan, start, ss, tr, z, h, yaw, slope, inv_tr, dz, dh, dyaw;
  VectorXi side, transition_phase;
  std::vector<bool> run;
  MatrixXd region;  // (J, 4) x_min, x_max, y_min, y_max (infinite: none)
};

// The plan sampled at t_k + i delta, i = 0..P (length P + 1).
struct Timeline {
  VectorXd t_s, slide, z_mc_m, h_m, yaw_rad, slope_rad;
  VectorXi step, phase;
  std::vector<bool> flight;
  double time_left_s = 0;
  int first_index = 0;  // index in the plan of window.steps[0]
  WindowArrays window;
  bool tilted = false;
};

Timeline sample_plan(const Plan& plan, double t_k_s, double delta_s, int n_samples);

}  // namespace ismpc::mpc
