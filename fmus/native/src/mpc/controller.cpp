#include "ismpc/mpc/controller.hpp"

#include <chrono>
#include <cmath>
#include <limits>

namespace ismpc::mpc {

namespace {

const char* kPhaseNames[] = {"single", "double", "flight"};

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

IsMpc::IsMpc(const MpcParams& params)
    : params_((params.validate(), params)),
      vmodel_(params),
      // QP-z has box constraints only; its solution moves too much between ticks for a warm start
      z_backend_(1e-7, 200, true, false) {
  for (const char* key : {"x", "y", "xy"}) xy_backends_.emplace(key, ProxQpWorkspace(1e-9, 200, false, true));
}

MpcOutput IsMpc::step(double t_s, const ComState& com, const Plan& plan, const double* swing_foot_xy) {
  const auto t0 = std::chrono::steady_clock::now();
  const MpcParams& p = params_;
  const int C = p.C();
  const double g = p.gravity_mps2, m = p.mass_kg;
  const Eigen::Vector3d& pos = com.position_m;
  const Eigen::Vector3d& vel = com.velocity_mps;
  const Timeline tl = sample_plan(plan, t_s, p.delta_s, p.P());

  // stage 1: QP-z
  const double f_prev = f_prev_N_ ? *f_prev_N_ : m * g;
  std::optional<VectorXd> rise;
  if (tl.tilted) rise = ramp_rise_m(tl, pos[0], vel[0]);  // h above the ramp under the CoM
  const Problem zp = build_qp_z(vmodel_, tl, pos[2], vel[2], f_prev, rise ? &*rise : nullptr);
  // the exact box solver, from last tick's lower-active samples one sample earlier
  auto [zsol, active] = solve_box_qp(zp, z_active_lo_ ? &*z_active_lo_ : nullptr, true);
  z_active_lo_ = active;
  if (!zsol.found) zsol = z_backend_.solve(zp);
  VectorXd w;
  if (zsol.found) {
    w = zsol.x;
  } else {  // box-constrained and convex: only a numerical failure lands here
    w = VectorXd::Constant(C, f_prev / (m * g)).cwiseMax(zp.l).cwiseMin(zp.u);
  }
  const VerticalPrediction vpred = vertical_prediction(vmodel_, tl, pos[2], vel[2], w);

  // stage 2: QP-xy with lambda from QP-z
  const double h_end = vpred.z_m[C] - tl.z_mc_m[C];
  const double x0[2] = {pos[0], vel[0]}, y0[2] = {pos[1], vel[1]};
  const double* prev = zmp_prev_xy_ ? zmp_prev_xy_->data() : nullptr;
  const int j0 = tl.step[0];
  const double start0 = tl.window.start[j0];
  if (support_ && support_->start_s != start0) previous_support_ = support_;
  const HorizontalProblem hp = build_qp_xy(p, tl, vpred.lambda_1ps2, h_end, x0, y0, t_s, prev, swing_foot_xy,
                                           adapted_xy_, previous_support_ ? &*previous_support_ : nullptr);
  support_ = Support{start0, hp.fvars.xy_m(0, 0), hp.fvars.xy_m(0, 1), tl.window.side[j0],
                     static_cast<bool>(tl.window.run[static_cast<std::size_t>(j0)])};
  const XySolution xs = solve_xy(hp);
  const VectorXd& x_sol = xs.x;

  // first inputs and the exact one-interval prediction
  const int n1 = C + p.max_footsteps;
  const double zx = x_sol[0], zy = x_sol[n1];
  const bool support0 = tl.phase[0] != FLIGHT;
  const double lam0 = vpred.lambda_1ps2[0];
  const double p00 = hp.phi[0][0], p01 = hp.phi[0][1], p10 = hp.phi[1][0], p11 = hp.phi[1][1];
  const double b0 = hp.B[0], b1 = hp.B[1];
  const double x = pos[0], vx = vel[0], y = pos[1], vy = vel[1];
  MpcOutput out;
  out.t_s = t_s;
  out.com_position_m << p00 * x + p01 * vx + b0 * zx, p00 * y + p01 * vy + b0 * zy, vpred.z_m[1];
  out.com_velocity_mps << p10 * x + p11 * vx + b1 * zx, p10 * y + p11 * vy + b1 * zy, vpred.zdot_mps[1];
  out.com_acceleration_mps2 << lam0 * (x - zx), lam0 * (y - zy), g * w[0] - g;

  const FootstepVars& fv = hp.fvars;
  const WindowArrays& win = tl.window;
  const Eigen::Index K = fv.indices.size();
  out.footsteps_m.resize(K, 4);
  for (Eigen::Index n = 0; n < K; ++n) {
    out.footsteps_m(n, 0) = fv.xy_m(n, 0);
    out.footsteps_m(n, 1) = fv.xy_m(n, 1);
    out.footsteps_m(n, 2) = win.z[fv.indices[n]];
    out.footsteps_m(n, 3) = win.yaw_plan[fv.indices[n]];
    const int slot = fv.var_slot[n];
    if (slot < 0) continue;
    const double fx = x_sol[C + slot], fy = x_sol[n1 + C + slot];
    out.footsteps_m(n, 0) = fx;
    out.footsteps_m(n, 1) = fy;
    adapted_xy_[win.steps[static_cast<std::size_t>(fv.indices[n])].start_s] = {fx, fy};
  }
  if (adapted_xy_.size() > 64)  // forget footsteps long behind
    for (auto it = adapted_xy_.begin(); it != adapted_xy_.end();)
      it = it->first < t_s - 10.0 ? adapted_xy_.erase(it) : std::next(it);

  f_prev_N_ = w[0] * m * g;
  if (support0) zmp_prev_xy_ = Eigen::Vector2d(zx, zy); else zmp_prev_xy_.reset();
  last_xy_solution_ = x_sol;
  ++ticks_;
  const int phase = tl.phase[0];
  out.phase = kPhaseNames[phase];
  out.support_side = phase == SINGLE ? side_name(win.steps[static_cast<std::size_t>(j0)].side)
                                     : (phase == FLIGHT ? "none" : "both");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (support0) out.zmp_m << zx, zy, tl.z_mc_m[0]; else out.zmp_m << nan, nan, nan;
  out.f_z_N = w[0] * m * g;
  out.lambda_1ps2 = lam0;
  out.com_height_ref_m = tl.z_mc_m[1] + tl.h_m[1] + (rise ? (*rise)[1] : 0.0);
  out.footstep_indices = fv.indices.array() + tl.first_index;
  out.next_footstep_index = fv.next_index + tl.first_index;
  out.phase_time_left_s = tl.time_left_s;
  out.qp_z_status = zsol.status;
  out.qp_xy_status = xs.status;
  out.fallback = xs.fallback;
  out.qp_z_ms = zsol.solve_ms;
  out.qp_xy_ms = xs.ms;
  out.zmp_prediction_m.resize(C, 2);
  for (int i = 0; i < C; ++i) {
    const bool flight = tl.flight[static_cast<std::size_t>(i)];
    out.zmp_prediction_m(i, 0) = flight ? nan : x_sol[i];
    out.zmp_prediction_m(i, 1) = flight ? nan : x_sol[n1 + i];
  }
  out.z_prediction_m = vpred.z_m;
  out.tick_ms = ms_since(t0);
  return out;
}

IsMpc::XySolution IsMpc::solve_xy(const HorizontalProblem& hp) {
  std::vector<const Problem*> problems;
  std::vector<std::string> names;
  if (hp.coupled) {
    problems = {&*hp.problem};
    names = {"xy"};
  } else {
    problems = {&*hp.axes[0], &*hp.axes[1]};
    names = {"x", "y"};
  }
  XySolution out;
  std::vector<VectorXd> parts;
  std::vector<std::string> statuses;
  bool relaxed = false, all_found = true;
  int budget = kXyIterationsPerTick;  // ProxQP outer iterations left this tick
  // QP-x and QP-y share their Hessian: one factor for both
  const auto t0 = std::chrono::steady_clock::now();
  Factor factor;
  const bool factored = cholesky(problems[0]->H, factor);
  out.ms += ms_since(t0);
  for (std::size_t k = 0; k < problems.size(); ++k) {
    const Problem& prob = *problems[k];
    const std::string& name = names[k];
    Solution sol;
    if (factored) {  // exact active sets from last tick's working rows, one sample earlier
      std::optional<std::pair<BoolVec, BoolVec>> guess;
      auto it = xy_working_.find(name);
      if (it != xy_working_.end() && it->second.first.size() == prob.C.rows())
        guess = shifted_working_set(it->second.first, it->second.second, prob.l, prob.u, params_.C(), name == "xy");
      ActiveSetResult r = solve_active_set(prob, factor, guess ? &guess->first : nullptr,
                                           guess ? &guess->second : nullptr);
      if (r.solution.found) xy_working_[name] = {r.at_lo, r.at_hi};
      sol = r.solution;
      out.ms += sol.solve_ms;
    }
    if (!sol.found) {
      sol = xy_backends_.at(name).solve(prob, budget);
      out.ms += sol.solve_ms;
      budget -= sol.iterations;
    }
    if (!sol.found) {
      const Solution relaxed_sol = xy_backends_.at(name).solve(relax_stability(prob), budget);
      out.ms += relaxed_sol.solve_ms;
      budget -= relaxed_sol.iterations;
      if (relaxed_sol.found) {
        relaxed = true;
        sol = relaxed_sol;
      }
    }
    statuses.push_back(sol.found ? sol.status : name + ":" + sol.status);
    all_found = all_found && sol.found;
    parts.push_back(sol.x);
  }
  out.status = statuses[0];
  if (statuses.size() > 1 && statuses[1] != statuses[0]) out.status += " " + statuses[1];
  if (all_found) {
    if (relaxed) ++fallbacks_;
    Eigen::Index n = 0;
    for (const auto& part : parts) n += part.size();
    out.x.resize(n);
    Eigen::Index off = 0;
    for (const auto& part : parts) { out.x.segment(off, part.size()) = part; off += part.size(); }
    out.fallback = relaxed ? "relaxed_stability" : "";
    return out;
  }
  ++fallbacks_;
  const int C = params_.C();
  VectorXd prev;
  if (last_xy_solution_) {
    prev = *last_xy_solution_;
  } else {  // nothing to shift: the unconstrained minimiser of the cost
    Eigen::Index n = 0;
    for (const Problem* q : problems) n += q->n();
    prev.resize(n);
    Eigen::Index off = 0;
    for (const Problem* q : problems) {
      prev.segment(off, q->n()) = q->H.completeOrthogonalDecomposition().solve(-q->g);
      off += q->n();
    }
  }
  out.x = prev;
  for (int off : {0, C + params_.max_footsteps})
    for (int i = 0; i + 1 < C; ++i) out.x[off + i] = prev[off + i + 1];
  out.fallback = "shifted_previous";
  return out;
}

}  // namespace ismpc::mpc
