// QP-xy: ZMP samples and footstep adaptation (paper section 5.3, turning, section 9), with the
// exact VH-IP discretisation and the stability constraint (ismpc/fmus/mpc/horizontal.py and
// dynamics.py have the formulation). Variables [x_z (C), x_f (F), y_z (C), y_f (F)].
#include <cmath>

#include "ismpc/mpc/stages.hpp"

namespace ismpc::mpc {

namespace {

constexpr double kLambdaFlight = 1e-12;  // below this lambda the interval is ballistic

// Phi (2x2) and B (2) of each interval, packed as rows [p00 p01 p10 p11 b0 b1].
MatrixXd interval_matrices(const VectorXd& lambda, int n, double delta_s) {
  MatrixXd out(n, 6);
  for (int i = 0; i < n; ++i) {
    const double lam = lambda[i];
    if (lam <= kLambdaFlight) {
      out.row(i) << 1.0, delta_s, 0.0, 1.0, 0.0, 0.0;
      continue;
    }
    const double omega = std::sqrt(lam), ch = std::cosh(omega * delta_s), sh = std::sinh(omega * delta_s);
    out.row(i) << ch, sh / omega, sh * omega, ch, 1.0 - ch, -sh * omega;
  }
  return out;
}

// Coefficients of the stability constraint (22): c_zmp (n), c_state (2).
void stability_row(const MatrixXd& pb, double omega_lip, VectorXd& c_zmp, double c_state[2]) {
  const Eigen::Index n = pb.rows();
  c_zmp.resize(n);
  double r0 = 1.0, r1 = 1.0 / omega_lip;
  for (Eigen::Index i = n - 1; i >= 0; --i) {
    c_zmp[i] = r0 * pb(i, 4) + r1 * pb(i, 5);
    const double n0 = r0 * pb(i, 0) + r1 * pb(i, 2), n1 = r0 * pb(i, 1) + r1 * pb(i, 3);
    r0 = n0;
    r1 = n1;
  }
  c_state[0] = r0;
  c_state[1] = r1;
}

// Weights of the anticipative tail (23)-(24).
VectorXd tail_weights(double omega_lip, double delta_s, int n_tail) {
  VectorXd w(n_tail + 1);
  double edge = 1.0;
  for (int i = 0; i < n_tail; ++i) {
    const double nxt = std::exp(-omega_lip * delta_s * (i + 1));
    w[i] = edge - nxt;
    edge = nxt;
  }
  w[n_tail] = edge;
  return w;
}

bool rotated(const Timeline& tl, int C, const VectorXi& indices) {
  const VectorXd& plan_yaw = tl.window.yaw_plan;
  if (!(plan_yaw.array() != 0.0).any()) return false;
  for (int i = 0; i < C; ++i)
    if (!tl.flight[static_cast<std::size_t>(i)] && std::abs(std::sin(tl.yaw_rad[i])) > 1e-12) return true;
  for (Eigen::Index k = 0; k < indices.size(); ++k)
    if (std::abs(std::sin(plan_yaw[indices[k]])) > 1e-12) return true;
  return false;
}

}  // namespace

HorizontalProblem build_qp_xy(const MpcParams& params, const Timeline& tl, const VectorXd& lambda,
                              double h_end_m, const double x0[2], const double y0[2], double t_k_s,
                              const double* prev_zmp_xy, const double* swing_foot_xy,
                              const Landed& landed_xy, const Support* previous_support) {
  const int C = params.C(), F = params.max_footsteps, n1 = C + F;
  const double d = params.delta_s, g = params.gravity_mps2;
  auto [fv, fr] = footstep_terms(params, tl, t_k_s, swing_foot_xy, landed_xy);
  HorizontalProblem hp;
  hp.omega_lip = std::sqrt(g / std::max(h_end_m, 1e-3));  // lambda_LIP = g / h^{k+C}
  const double omega = hp.omega_lip;
  const double half_x = params.zmp_box_x_m / 2, half_y = params.zmp_box_y_m / 2;
  const bool coupled = rotated(tl, C, fv.indices);

  std::vector<bool> support(static_cast<std::size_t>(C));
  for (int i = 0; i < C; ++i) support[static_cast<std::size_t>(i)] = !tl.flight[static_cast<std::size_t>(i)];
  const bool first_kept = prev_zmp_xy != nullptr && support[0];
  const double prev_zmp[2] = {prev_zmp_xy ? prev_zmp_xy[0] : 0.0, prev_zmp_xy ? prev_zmp_xy[1] : 0.0};
  const Eigen::Index P1 = tl.step.size();
  const int first_step = fv.indices[0];
  const MatrixXd pb = interval_matrices(lambda, C, d);
  VectorXd c_zmp;
  double c_state[2];
  stability_row(pb, omega, c_zmp, c_state);
  const VectorXd tw = tail_weights(omega, d, static_cast<int>(P1) - 1 - C);

  // moving constraint centre mc = Wv f + c_xy (eq. (8))
  MatrixXd Wv = MatrixXd::Zero(P1, F), c_xy = MatrixXd::Zero(P1, 2);
  for (Eigen::Index i = 0; i < P1; ++i)
    for (int t = 0; t < 2; ++t) {
      const int jj = tl.step[i] - first_step + t;
      const double wgt = t ? tl.slide[i] : 1.0 - tl.slide[i];
      const int s = fv.var_slot[jj];
      if (s >= 0) {
        Wv(i, s) += wgt;
      } else {
        c_xy(i, 0) += wgt * fv.xy_m(jj, 0);
        c_xy(i, 1) += wgt * fv.xy_m(jj, 1);
      }
    }
  if (params.swing_zmp_gain_m_per_mps2 != 0.0)
    c_xy += swing_zmp_offset(tl, params.swing_zmp_gain_m_per_mps2, fv.xy_m, previous_support);
  // cost of one axis: 2 (I + alpha D' diag(keep) D) on the ZMP, the moving constraint, the pins
  VectorXd keep = VectorXd::Zero(C);
  keep[0] = first_kept ? 1.0 : 0.0;
  for (int i = 1; i < C; ++i) keep[i] = support[static_cast<std::size_t>(i)] && support[static_cast<std::size_t>(i - 1)] ? 1.0 : 0.0;
  const double alpha = params.alpha_xy, beta = params.beta_xy;
  MatrixXd H1 = MatrixXd::Zero(n1, n1);
  for (int i = 0; i < C; ++i) {
    const double nxt = i + 1 < C ? keep[i + 1] : 0.0;
    H1(i, i) = 2.0 + 2.0 * alpha * (keep[i] + nxt);
    if (i > 0) H1(i - 1, i) = H1(i, i - 1) = -2.0 * alpha * keep[i];
  }
  VectorXd diag_f = VectorXd::Ones(F);
  MatrixXd cand = MatrixXd::Zero(F, 2);
  for (Eigen::Index jj = 0; jj < fv.var_slot.size(); ++jj) {
    const int s = fv.var_slot[jj];
    if (s >= 0) {
      diag_f[s] = 2.0 * beta;
      cand(s, 0) = fv.xy_m(jj, 0);
      cand(s, 1) = fv.xy_m(jj, 1);
    }
  }
  MatrixXd q = MatrixXd::Zero(2, n1);
  for (int i = 0; i < C; ++i) {
    if (!support[static_cast<std::size_t>(i)]) continue;
    for (int s = 0; s < F; ++s) {
      H1(i, C + s) = H1(C + s, i) = -2.0 * Wv(i, s);
      for (int s2 = 0; s2 < F; ++s2) H1(C + s, C + s2) += 2.0 * Wv(i, s) * Wv(i, s2);
      for (int k = 0; k < 2; ++k) q(k, C + s) += 2.0 * Wv(i, s) * c_xy(i, k);
    }
    q(0, i) = -2.0 * c_xy(i, 0);
    q(1, i) = -2.0 * c_xy(i, 1);
  }
  for (int s = 0; s < F; ++s) {
    H1(C + s, C + s) += diag_f[s];
    for (int k = 0; k < 2; ++k) q(k, C + s) -= diag_f[s] * cand(s, k);
  }
  if (first_kept) {
    q(0, 0) -= 2.0 * alpha * prev_zmp[0];
    q(1, 0) -= 2.0 * alpha * prev_zmp[1];
  }
  // stability constraint (22)/(24): c_zmp . X_z + c_state . x0 = tail . (Wv f + c)
  VectorXd a = VectorXd::Zero(n1);
  a.head(C) = c_zmp;
  double b[2] = {0.0, 0.0};
  for (Eigen::Index i = 0; i < tw.size(); ++i) {
    for (int s = 0; s < F; ++s) a[C + s] -= tw[i] * Wv(C + i, s);
    b[0] += tw[i] * c_xy(C + i, 0);
    b[1] += tw[i] * c_xy(C + i, 1);
  }
  b[0] -= c_state[0] * x0[0] + c_state[1] * x0[1];
  b[1] -= c_state[0] * y0[0] + c_state[1] * y0[1];
  hp.phi[0][0] = pb(0, 0); hp.phi[0][1] = pb(0, 1); hp.phi[1][0] = pb(0, 2); hp.phi[1][1] = pb(0, 3);
  hp.B[0] = pb(0, 4); hp.B[1] = pb(0, 5);
  hp.coupled = coupled;
  const Eigen::Index nk = fr.rows.size();

  if (!coupled) {  // the paper's QP-x and QP-y: ZMP (13), footstep bounds (14)/(16), kinematics (15)
    const int m = C + 2 * F;
    for (int k = 0; k < 2; ++k) {
      Problem pr;
      pr.H = H1;
      pr.g = q.row(k).transpose();
      pr.A = a.transpose();
      pr.b = VectorXd::Constant(1, b[k]);
      pr.C = MatrixXd::Zero(m, n1);
      pr.l.resize(m);
      pr.u.resize(m);
      const double half = k == 0 ? half_x : half_y;
      for (int i = 0; i < C; ++i) {
        pr.C(i, i) = 1.0;
        for (int s = 0; s < F; ++s) pr.C(i, C + s) = -Wv(i, s);
        if (support[static_cast<std::size_t>(i)]) {
          pr.l[i] = c_xy(i, k) - half;
          pr.u[i] = c_xy(i, k) + half;
        } else {
          pr.l[i] = -INF;
          pr.u[i] = INF;
        }
      }
      for (int s = 0; s < F; ++s) {
        pr.C(C + s, C + s) = 1.0;
        pr.l[C + s] = fr.lb[k * F + s];
        pr.u[C + s] = fr.ub[k * F + s];
        pr.l[C + F + s] = fr.lk[k * F + s];
        pr.u[C + F + s] = fr.uk[k * F + s];
      }
      for (Eigen::Index e = 0; e < nk; ++e) {
        const int r = fr.rows[e], c = fr.cols[e];
        if (r / F == k && c / n1 == k)  // the other axis' entries are zero when nothing is rotated
          pr.C(C + F + r - k * F, c - k * n1) = fr.vals[e];
      }
      hp.axes[k] = std::move(pr);
    }
    hp.fvars = std::move(fv);
    return hp;
  }
  // ZMP constraints (13) in the frame of the moving region: rows R(yaw)^T (p_z - p_mc)
  MatrixXd M = MatrixXd::Zero(C, n1);
  for (int i = 0; i < C; ++i) {
    M(i, i) = 1.0;
    for (int s = 0; s < F; ++s) M(i, C + s) = -Wv(i, s);
  }
  const int rows_total = 2 * C + 4 * F;
  Problem pr;
  pr.H = MatrixXd::Zero(2 * n1, 2 * n1);
  pr.H.topLeftCorner(n1, n1) = H1;
  pr.H.bottomRightCorner(n1, n1) = H1;
  pr.g.resize(2 * n1);
  pr.g << q.row(0).transpose(), q.row(1).transpose();
  pr.A = MatrixXd::Zero(2, 2 * n1);
  pr.A.block(0, 0, 1, n1) = a.transpose();
  pr.A.block(1, n1, 1, n1) = a.transpose();
  pr.b.resize(2);
  pr.b << b[0], b[1];
  pr.C = MatrixXd::Zero(rows_total, 2 * n1);
  pr.l.resize(rows_total);
  pr.u.resize(rows_total);
  for (int i = 0; i < C; ++i) {
    const double cz = std::cos(tl.yaw_rad[i]), sz = std::sin(tl.yaw_rad[i]);
    pr.C.block(i, 0, 1, n1) = cz * M.row(i);
    pr.C.block(i, n1, 1, n1) = sz * M.row(i);
    pr.C.block(C + i, 0, 1, n1) = -sz * M.row(i);
    pr.C.block(C + i, n1, 1, n1) = cz * M.row(i);
    const double shift[2] = {cz * c_xy(i, 0) + sz * c_xy(i, 1), -sz * c_xy(i, 0) + cz * c_xy(i, 1)};
    const double halves[2] = {half_x, half_y};
    for (int k = 0; k < 2; ++k) {
      const int r = k * C + i;
      const bool active = support[static_cast<std::size_t>(i)];
      pr.l[r] = active ? shift[k] - halves[k] : -INF;
      pr.u[r] = active ? shift[k] + halves[k] : INF;
    }
  }
  for (int s = 0; s < F; ++s) {
    pr.C(2 * C + s, C + s) = 1.0;
    pr.C(2 * C + F + s, n1 + C + s) = 1.0;
  }
  pr.l.segment(2 * C, 2 * F) = fr.lb;
  pr.u.segment(2 * C, 2 * F) = fr.ub;
  for (Eigen::Index e = 0; e < nk; ++e) pr.C(2 * C + 2 * F + fr.rows[e], fr.cols[e]) = fr.vals[e];
  pr.l.segment(2 * C + 2 * F, 2 * F) = fr.lk;
  pr.u.segment(2 * C + 2 * F, 2 * F) = fr.uk;
  hp.problem = std::move(pr);
  hp.fvars = std::move(fv);
  return hp;
}

Problem relax_stability(const Problem& p, double weight) {
  auto [A, b] = scaled_equalities(p.A, p.b);
  Problem out;
  out.H = p.H + 2.0 * weight * A.transpose() * A;
  out.g = p.g - 2.0 * weight * A.transpose() * b;
  out.A = MatrixXd::Zero(0, p.n());
  out.b = VectorXd::Zero(0);
  out.C = p.C;
  out.l = p.l;
  out.u = p.u;
  return out;
}

}  // namespace ismpc::mpc
