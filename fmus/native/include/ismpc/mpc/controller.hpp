// The IS-MPC tick: QP-z, then QP-xy with lambda from QP-z, then the first inputs (paper section
// 5); the C++ twin of ismpc/fmus/mpc/controller.py.
#pragma once

#include <Eigen/Dense>
#include <map>
#include <optional>
#include <string>

#include "ismpc/common/plan.hpp"
#include "ismpc/mpc/params.hpp"
#include "ismpc/mpc/qp.hpp"
#include "ismpc/mpc/stages.hpp"

namespace ismpc::mpc {

struct ComState {  // CoM at t_k, world frame
  Eigen::Vector3d position_m, velocity_mps;
};

// What one tick produces; CoM values are the prediction at t_k + delta.
struct MpcOutput {
  double t_s = 0;
  Eigen::Vector3d com_position_m, com_velocity_mps, com_acceleration_mps2, zmp_m;  // zmp NaN in flight
  double f_z_N = 0, lambda_1ps2 = 0, com_height_ref_m = 0;
  Eigen::MatrixXd footsteps_m;   // (K, 4) adapted x, y, z, yaw from the support on
  Eigen::VectorXi footstep_indices;  // their indices in the plan
  int next_footstep_index = 0;
  std::string phase, support_side, qp_z_status, qp_xy_status, fallback;
  double phase_time_left_s = 0, qp_z_ms = 0, qp_xy_ms = 0, tick_ms = 0;
  Eigen::MatrixXd zmp_prediction_m;  // (C, 2) ZMP samples over the control horizon (NaN in flight)
  Eigen::VectorXd z_prediction_m;    // (C+1) CoM height prediction
};

class IsMpc {
 public:
  explicit IsMpc(const MpcParams& params);
  MpcOutput step(double t_s, const ComState& com, const Plan& plan, const double* swing_foot_xy);
  const MpcParams& params() const { return params_; }
  int fallbacks() const { return fallbacks_; }
  int ticks() const { return ticks_; }

 private:
  struct XySolution {
    VectorXd x;
    std::string status, fallback;
    double ms = 0;
  };
  XySolution solve_xy(const HorizontalProblem& hp);

  MpcParams params_;
  VerticalModel vmodel_;
  ProxQpWorkspace z_backend_;
  std::map<std::string, ProxQpWorkspace> xy_backends_;
  // memory between ticks
  std::optional<double> f_prev_N_;
  std::optional<Eigen::Vector2d> zmp_prev_xy_;
  std::optional<VectorXd> last_xy_solution_;
  std::optional<BoolVec> z_active_lo_;
  std::map<std::string, std::pair<BoolVec, BoolVec>> xy_working_;
  Landed adapted_xy_;
  // the footstep under the robot last tick and the one before it (swing_momentum.cpp)
  std::optional<Support> support_, previous_support_;
  int fallbacks_ = 0, ticks_ = 0;
};

}  // namespace ismpc::mpc
