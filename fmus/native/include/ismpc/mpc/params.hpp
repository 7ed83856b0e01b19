// Parameters of the two-stage IS-MPC (paper sections 7 and 8); the C++ twin of
// ismpc/fmus/mpc/params.py. Units in the names.
#pragma once

#include <string>

namespace ismpc::mpc {

struct MpcParams {
  double mass_kg = 0;                 // m, total robot mass
  double delta_s = 0;                 // sampling time
  double control_horizon_s = 0;       // T_c = C delta
  double preview_horizon_s = 0;       // T_p = P delta
  double f_min_N = 0;                 // f_z^min of eq. (9) on flat ground
  double zmp_box_x_m = 0, zmp_box_y_m = 0;  // d_z: moving constraint region, eq. (13)
  double kin_box_x_m = 0, kin_box_y_m = 0;  // d^0_a: kinematic admissible region, eq. (15)
  double lateral_displacement_m = 0;        // l of eq. (15)
  double alpha_z = 1e-5, beta_z = 1e-5;     // QP-z weights
  double alpha_xy = 1.0, beta_xy = 1e4;     // QP-xy weights
  double kin_sigma = 0.5;
  double kin_max_step_height_m = 0.25;      // Delta z_f^max
  double swing_speed_max_mps = 4.0;         // v_sw^max of eq. (16)
  double friction_coefficient = 1.0;        // mu
  double swing_zmp_gain_m_per_mps2 = 0.0;   // k: the CoP's shift per swing foot acceleration (swing_momentum.cpp)
  int max_footsteps = 4;                    // F
  std::string solver = "proxqp";            // only proxqp (exact active sets, then ProxQP) here
  bool footstep_adaptation = true;
  double gravity_mps2 = 9.81;

  int C() const;  // control horizon in samples
  int P() const;  // preview horizon in samples
  void validate() const;  // ConfigError naming the first invalid field
};

}  // namespace ismpc::mpc
