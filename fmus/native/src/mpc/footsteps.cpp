// The footsteps of QP-xy: which ones the QP moves, and their constraints (14), (15), (16)
// (ismpc/fmus/mpc/footsteps.py has the rules).
#include <algorithm>
#include <cmath>

#include "ismpc/mpc/stages.hpp"

namespace ismpc::mpc {

namespace {

constexpr double kEpsS = 1e-9;

// Time at which footstep j touches the ground (j >= 1).
double touchdown_s(const WindowArrays& w, Eigen::Index j) {
  return w.run[static_cast<std::size_t>(j - 1)] ? w.start[j] : w.start[j - 1] + w.ss[j - 1];
}

// Time at which the foot that lands as footstep j leaves the ground.
double liftoff_s(const WindowArrays& w, Eigen::Index j) {
  if (j >= 2 && w.side[j - 2] != SIDE_BOTH && w.run[static_cast<std::size_t>(j - 2)])
    return w.start[j - 2] + w.ss[j - 2];
  return w.start[j - 1];
}

}  // namespace

std::pair<FootstepVars, FootstepRows> footstep_terms(const MpcParams& p, const Timeline& tl, double t_k_s,
                                                     const double* swing_xy, const Landed& landed_xy) {
  const WindowArrays& w = tl.window;
  const int F = p.max_footsteps, C = p.C();
  const Eigen::Index j_lo = tl.step[0], j_hi = tl.step[tl.step.size() - 1] + 1;
  const Eigen::Index J = j_hi - j_lo + 1, n_steps = w.start.size();
  Eigen::Index nxt = j_lo + 1;
  if (nxt < n_steps && touchdown_s(w, nxt) <= t_k_s + kEpsS) ++nxt;
  FootstepVars fv;
  fv.indices.resize(J);
  fv.var_slot = VectorXi::Constant(J, -1);
  fv.xy_m.resize(J, 2);
  int count = 0;
  for (Eigen::Index n = 0; n < J; ++n) {
    const Eigen::Index j = j_lo + n;
    fv.indices[n] = static_cast<int>(j);
    const bool fixed = j < nxt || w.side[j] == SIDE_BOTH || j == n_steps - 1;
    if (!fixed && count < F) fv.var_slot[n] = count++;
    auto hit = landed_xy.find(w.start[j]);
    if (fv.var_slot[n] < 0 && hit != landed_xy.end()) {
      fv.xy_m(n, 0) = hit->second.first;
      fv.xy_m(n, 1) = hit->second.second;
    } else {
      fv.xy_m(n, 0) = w.x[j];
      fv.xy_m(n, 1) = w.y[j];
    }
  }
  fv.next_index = static_cast<int>(nxt);
  const int n1 = C + F;
  FootstepRows fr;
  fr.lb = fr.lk = VectorXd::Constant(2 * F, -INF);
  fr.ub = fr.uk = VectorXd::Constant(2 * F, INF);
  std::vector<int> rows, cols;
  std::vector<double> vals;
  for (Eigen::Index n = 0; n < J; ++n) {
    const int s = fv.var_slot[n];
    if (s < 0) continue;
    const Eigen::Index j = j_lo + n;
    double lo_x = w.region(j, 0), hi_x = w.region(j, 1), lo_y = w.region(j, 2), hi_y = w.region(j, 3);
    if (j == nxt && swing_xy != nullptr && t_k_s >= liftoff_s(w, j) - kEpsS) {
      const double reach = std::max(touchdown_s(w, j) - t_k_s, p.delta_s) * p.swing_speed_max_mps;
      lo_x = std::max(lo_x, swing_xy[0] - reach);
      lo_y = std::max(lo_y, swing_xy[1] - reach);
      hi_x = std::min(hi_x, swing_xy[0] + reach);
      hi_y = std::min(hi_y, swing_xy[1] + reach);
    }
    if (!p.footstep_adaptation) {
      lo_x = hi_x = w.x[j];
      lo_y = hi_y = w.y[j];
    }
    // an empty intersection keeps the patch side; an unbounded side is INF
    fr.lb[s] = std::max(lo_x, -INF);
    fr.lb[F + s] = std::max(lo_y, -INF);
    fr.ub[s] = std::min(std::max(hi_x, lo_x), INF);
    fr.ub[F + s] = std::min(std::max(hi_y, lo_y), INF);
    if (w.side[j - 1] == SIDE_BOTH || w.side[j] == SIDE_BOTH) continue;
    const double scale = 1.0 - p.kin_sigma * std::min(std::abs(w.z[j] - w.z[j - 1]) / p.kin_max_step_height_m, 1.0);
    const double lat = p.lateral_displacement_m * (w.side[j] == SIDE_LEFT ? 1.0 : -1.0);
    const double c = std::cos(w.yaw_plan[j - 1]), sn = std::sin(w.yaw_plan[j - 1]);
    const int s_prev = fv.var_slot[n - 1];
    for (int axis = 0; axis < 2; ++axis) {
      const int r = axis == 0 ? s : F + s;
      const double ax = axis == 0 ? c : -sn, ay = axis == 0 ? sn : c;
      const double center = axis == 0 ? 0.0 : lat;
      const double hw = scale * (axis == 0 ? p.kin_box_x_m : p.kin_box_y_m) / 2;
      rows.insert(rows.end(), {r, r});
      cols.insert(cols.end(), {C + s, n1 + C + s});
      vals.insert(vals.end(), {ax, ay});
      double cst = 0.0;
      if (s_prev >= 0) {
        rows.insert(rows.end(), {r, r});
        cols.insert(cols.end(), {C + s_prev, n1 + C + s_prev});
        vals.insert(vals.end(), {-ax, -ay});
      } else {
        cst = ax * fv.xy_m(n - 1, 0) + ay * fv.xy_m(n - 1, 1);
      }
      fr.lk[r] = center - hw + cst;
      fr.uk[r] = center + hw + cst;
    }
  }
  fr.rows = Eigen::Map<VectorXi>(rows.data(), static_cast<Eigen::Index>(rows.size()));
  fr.cols = Eigen::Map<VectorXi>(cols.data(), static_cast<Eigen::Index>(cols.size()));
  fr.vals = Eigen::Map<VectorXd>(vals.data(), static_cast<Eigen::Index>(vals.size()));
  return {fv, fr};
}

}  // namespace ismpc::mpc
