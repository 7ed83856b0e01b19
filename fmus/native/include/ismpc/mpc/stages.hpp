// The two QP stages of a tick (ismpc/fmus/mpc/vertical.py, footsteps.py, horizontal.py,
// dynamics.py): QP-z on the vertical force, then QP-xy on the ZMP and the footsteps.
#pragma once

#include <map>
#include <optional>

#include "ismpc/mpc/params.hpp"
#include "ismpc/mpc/qp.hpp"
#include "ismpc/mpc/timeline.hpp"

namespace ismpc::mpc {

// Constant matrices of the vertical prediction (depend only on C and delta).
struct VerticalModel {
  explicit VerticalModel(const MpcParams& params);
  MpcParams params;
  MatrixXd H, grad_ref;
  VectorXd grad_gravity, grad_z0, grad_zdot0;
  double beta_w;
};

struct VerticalPrediction {
  VectorXd z_m, zdot_mps, lambda_1ps2;  // (C+1), (C+1), (C)
};

VectorXd ramp_rise_m(const Timeline& tl, double x0_m, double vx0_mps);
Problem build_qp_z(const VerticalModel& model, const Timeline& tl, double z0_m, double zdot0_mps,
                   double f_prev_N, const VectorXd* rise_m);
VerticalPrediction vertical_prediction(const VerticalModel& model, const Timeline& tl, double z0_m,
                                       double zdot0_mps, const VectorXd& w);

// Which plan footsteps QP-xy moves: window indices, slot per index (-1 fixed), positions.
struct FootstepVars {
  VectorXi indices, var_slot;
  MatrixXd xy_m;  // (J, 2)
  int next_index = 0;
};
struct FootstepRows {
  VectorXd lb, ub, lk, uk;
  VectorXi rows, cols;
  VectorXd vals;
};
using Landed = std::map<double, std::pair<double, double>>;  // start_s -> adapted (x, y)

std::pair<FootstepVars, FootstepRows> footstep_terms(const MpcParams& params, const Timeline& tl,
                                                     double t_k_s, const double* swing_foot_xy,
                                                     const Landed& landed_xy);

struct HorizontalProblem {
  std::optional<Problem> problem;   // coupled QP-xy
  std::optional<Problem> axes[2];   // QP-x and QP-y when no row couples the axes
  FootstepVars fvars;
  bool coupled = false;
  double omega_lip = 0;
  double phi[2][2] = {}, B[2] = {};  // the first interval [t_k, t_k + delta]
};

// A footstep the robot stood on: where (world x, y, m), its side code (SIDE_LEFT, ...) and whether
// the step from it ran.
struct Support {
  double start_s = 0, x_m = 0, y_m = 0;
  int side = SIDE_BOTH;
  bool run = false;
};

HorizontalProblem build_qp_xy(const MpcParams& params, const Timeline& tl, const VectorXd& lambda_1ps2,
                              double h_end_m, const double x0[2], const double y0[2], double t_k_s,
                              const double* prev_zmp_xy, const double* swing_foot_xy,
                              const Landed& landed_xy, const Support* previous_support = nullptr);
Problem relax_stability(const Problem& p, double weight = 1e4);

// (P + 1, 2) offsets of the moving constraint centre for the swing leg's momentum (world x, y, m);
// all zero when gain_m_per_mps2 is 0. previous_support: the footstep stood on before the current
// one, where the current swing lifted off (swing_momentum.cpp)
// xy_m: FootstepVars::xy_m (row n: window footstep tl.step[0] + n)
MatrixXd swing_zmp_offset(const Timeline& tl, double gain_m_per_mps2, const MatrixXd& xy_m,
                          const Support* previous_support);

}  // namespace ismpc::mpc
