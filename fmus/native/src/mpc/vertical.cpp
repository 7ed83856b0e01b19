// QP-z: the vertical ground reaction force over the control horizon (paper section 5.2;
// ismpc/fmus/mpc/vertical.py has the formulation and the tilted patches of section 9).
#include <algorithm>
#include <cmath>

#include "ismpc/mpc/stages.hpp"

namespace ismpc::mpc {

VerticalModel::VerticalModel(const MpcParams& p) : params(p) {
  const int C = p.C();
  const double d = p.delta_s;
  MatrixXd Sv = MatrixXd::Zero(C, C), Sz = MatrixXd::Zero(C, C), Dm = MatrixXd::Identity(C, C);
  VectorXd n_delta(C);
  for (int r = 0; r < C; ++r) {
    const int n = r + 1;
    n_delta[r] = d * n;
    for (int i = 0; i < n; ++i) {
      Sv(r, i) = d;                                   // zdot^{k+n} = zdot^k + Sv a
      Sz(r, i) = d * d * (static_cast<double>(n - i) - 0.5);  // z^{k+n} = z^k + n d zdot^k + Sz a
    }
    if (r > 0) Dm(r, r - 1) = -1.0;  // differences, the first against the previous
  }
  const double g = p.gravity_mps2, mg = p.mass_kg * p.gravity_mps2;
  const MatrixXd Az = Sz * g, Av = Sv * g;  // sensitivities of z, zdot to w
  beta_w = p.beta_z * mg * mg;
  H = 2.0 * (Az.transpose() * Az + p.alpha_z * Av.transpose() * Av + beta_w * Dm.transpose() * Dm);
  const MatrixXd AzT = Az.transpose(), AvT = Av.transpose();
  grad_ref = 2.0 * AzT;
  grad_gravity = 2.0 * (AzT * Sz + p.alpha_z * AvT * Sv) * VectorXd::Constant(C, g);
  grad_z0 = 2.0 * AzT * VectorXd::Ones(C);
  grad_zdot0 = 2.0 * (AzT * n_delta + p.alpha_z * AvT * VectorXd::Ones(C));
}

VectorXd ramp_rise_m(const Timeline& tl, double x0_m, double vx0_mps) {
  const Eigen::Index n = tl.t_s.size();
  VectorXd out(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double x_com = x0_m + vx0_mps * (tl.t_s[i] - tl.t_s[0]);
    out[i] = std::tan(tl.slope_rad[i]) * (x_com - tl.window.x[tl.step[i]]);
  }
  return out;
}

Problem build_qp_z(const VerticalModel& model, const Timeline& tl, double z0_m, double zdot0_mps,
                   double f_prev_N, const VectorXd* rise_m) {
  const MpcParams& p = model.params;
  const int C = p.C();
  const double g = p.gravity_mps2, mg = p.mass_kg * p.gravity_mps2;
  VectorXd z_ref(C);
  for (int i = 0; i < C; ++i)  // eq. (11), on a ramp h above it
    z_ref[i] = tl.z_mc_m[i + 1] + tl.h_m[i + 1] + (rise_m ? (*rise_m)[i + 1] : 0.0);
  Problem q;
  q.H = model.H;
  q.g = z0_m * model.grad_z0 + zdot0_mps * model.grad_zdot0 - model.grad_ref * z_ref - model.grad_gravity;
  q.g[0] -= 2.0 * model.beta_w * (f_prev_N / mg);
  q.A = MatrixXd::Zero(0, C);
  q.b = VectorXd::Zero(0);
  q.C = MatrixXd::Identity(C, C);
  q.l.resize(C);
  q.u.resize(C);
  const double w_min_level = p.f_min_N / mg, w_per_sin = p.mass_kg * g / p.friction_coefficient / mg;
  for (int i = 0; i < C; ++i) {
    if (tl.flight[static_cast<std::size_t>(i)]) {  // (10)
      q.l[i] = q.u[i] = 0.0;
    } else {  // (9) with the slope-raised minimum
      q.l[i] = w_min_level + w_per_sin * std::abs(std::sin(tl.slope_rad[i]));
      q.u[i] = INF;
    }
  }
  return q;
}

VerticalPrediction vertical_prediction(const VerticalModel& model, const Timeline& tl, double z0_m,
                                       double zdot0_mps, const VectorXd& w) {
  const MpcParams& p = model.params;
  const int C = static_cast<int>(w.size());
  const double g = p.gravity_mps2, d = p.delta_s;
  VerticalPrediction out{VectorXd(C + 1), VectorXd(C + 1), VectorXd::Zero(C)};
  out.z_m[0] = z0_m;
  out.zdot_mps[0] = zdot0_mps;
  for (int i = 0; i < C; ++i) {
    const double a = g * w[i] - g;
    out.z_m[i + 1] = out.z_m[i] + d * out.zdot_mps[i] + 0.5 * d * d * a;
    out.zdot_mps[i + 1] = out.zdot_mps[i] + d * a;
    if (!tl.flight[static_cast<std::size_t>(i)])
      out.lambda_1ps2[i] = g * w[i] / std::max(out.z_m[i] - tl.z_mc_m[i], 1e-3);
  }
  return out;
}

}  // namespace ismpc::mpc
