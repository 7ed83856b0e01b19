#include "ismpc/mpc/timeline.hpp"

#include <algorithm>
#include <cmath>

namespace ismpc::mpc {

namespace {

constexpr double kEpsS = 1e-9;
constexpr double kPi = 3.14159265358979323846;

int side_code(Side side) { return side == Side::left ? SIDE_LEFT : side == Side::right ? SIDE_RIGHT : SIDE_BOTH; }

// numpy.unwrap with period 2 pi
VectorXd unwrap(const VectorXd& p) {
  VectorXd up = p;
  double correction = 0.0;
  const double period = 2.0 * kPi, high = period / 2, low = -high;
  for (Eigen::Index i = 1; i < p.size(); ++i) {
    const double dd = p[i] - p[i - 1];
    double ddmod = std::fmod(dd - low, period);
    if (ddmod < 0) ddmod += period;  // numpy's mod takes the divisor's sign
    ddmod += low;
    if (ddmod == low && dd > 0) ddmod = high;
    double ph = ddmod - dd;
    if (std::abs(dd) < high) ph = 0.0;
    correction += ph;
    up[i] = p[i] + correction;
  }
  return up;
}

VectorXd to_next(const VectorXd& v) {
  VectorXd out = VectorXd::Zero(v.size());
  for (Eigen::Index j = 0; j + 1 < v.size(); ++j) out[j] = v[j + 1] - v[j];
  return out;
}

WindowArrays window_arrays(std::vector<Footstep> steps) {
  const Eigen::Index n = static_cast<Eigen::Index>(steps.size());
  WindowArrays a;
  a.x.resize(n); a.y.resize(n); a.yaw_plan.resize(n); a.start.resize(n); a.ss.resize(n);
  a.tr.resize(n); a.z.resize(n); a.h.resize(n); a.slope.resize(n); a.side.resize(n);
  a.transition_phase.resize(n); a.inv_tr.resize(n); a.region.resize(n, 4);
  a.run.resize(static_cast<std::size_t>(n));
  for (Eigen::Index j = 0; j < n; ++j) {
    const Footstep& f = steps[static_cast<std::size_t>(j)];
    a.x[j] = f.x_m; a.y[j] = f.y_m; a.yaw_plan[j] = f.yaw_rad; a.start[j] = f.start_s;
    a.ss[j] = f.single_support_s; a.tr[j] = f.transition_s; a.z[j] = f.z_m; a.h[j] = f.com_height_m;
    a.slope[j] = f.slope_rad; a.side[j] = side_code(f.side);
    a.run[static_cast<std::size_t>(j)] = f.mode == Mode::run;
    a.transition_phase[j] = f.mode == Mode::run ? FLIGHT : DOUBLE;
    a.inv_tr[j] = 1.0 / std::max(f.transition_s, kEpsS);
    if (f.region)
      a.region.row(j) << f.region->x_min_m, f.region->x_max_m, f.region->y_min_m, f.region->y_max_m;
    else
      a.region.row(j) << -HUGE_VAL, HUGE_VAL, -HUGE_VAL, HUGE_VAL;
  }
  a.yaw = a.yaw_plan;
  bool wraps = false;
  for (Eigen::Index j = 0; j + 1 < n; ++j) wraps = wraps || std::abs(a.yaw[j + 1] - a.yaw[j]) > kPi;
  if (wraps) a.yaw = unwrap(a.yaw);
  a.dz = to_next(a.z);
  a.dh = to_next(a.h);
  a.dyaw = to_next(a.yaw);
  a.steps = std::move(steps);
  return a;
}

// Footsteps extended, if needed, by standing on the last one until after t_end_s, and a final
// duplicate so that footstep j + 1 always exists.
std::vector<Footstep> padded(std::vector<Footstep> steps, double t_end_s) {
  Footstep& last = steps.back();
  if (last.end_s() <= t_end_s + kEpsS) {
    last.single_support_s = t_end_s - last.start_s + 1.0;
    last.transition_s = 0.0;
    last.mode = Mode::walk;
  }
  Footstep dup = steps.back();
  dup.start_s = steps.back().end_s();
  steps.push_back(dup);
  return steps;
}

std::size_t bisect_right(const std::vector<Footstep>& fs, double t) {
  return static_cast<std::size_t>(
      std::upper_bound(fs.begin(), fs.end(), t, [](double v, const Footstep& f) { return v < f.start_s; }) -
      fs.begin());
}

}  // namespace

Timeline sample_plan(const Plan& plan, double t_k_s, double delta_s, int n_samples) {
  const double t_end = t_k_s + delta_s * n_samples;
  const auto& fs = plan.footsteps;
  const std::size_t lo = static_cast<std::size_t>(
      std::max<long>(static_cast<long>(bisect_right(fs, t_k_s + kEpsS)) - 2, 0));
  const std::size_t hi = std::min(bisect_right(fs, t_end + kEpsS) + 1, fs.size());
  Timeline tl;
  tl.first_index = static_cast<int>(lo);
  tl.window = window_arrays(padded(std::vector<Footstep>(fs.begin() + lo, fs.begin() + std::max(hi, lo + 1)), t_end));
  const WindowArrays& a = tl.window;
  const int n = n_samples + 1;
  tl.t_s.resize(n); tl.slide.resize(n); tl.z_mc_m.resize(n); tl.h_m.resize(n); tl.yaw_rad.resize(n);
  tl.slope_rad = VectorXd::Zero(n); tl.step.resize(n); tl.phase.resize(n);
  tl.flight.assign(static_cast<std::size_t>(n), false);
  const Eigen::Index count = a.start.size();
  Eigen::Index jj = 0;
  {
    const double t = t_k_s + kEpsS;
    Eigen::Index k = 0;
    while (k < count && a.start[k] <= t) ++k;  // searchsorted side right
    jj = std::max<Eigen::Index>(k - 1, 0);
  }
  const Eigen::Index last = count - 2;
  for (int i = 0; i < n; ++i) {
    const double ti = t_k_s + delta_s * i;
    tl.t_s[i] = ti;
    while (jj + 1 < count && a.start[jj + 1] <= ti + kEpsS) ++jj;
    const Eigen::Index ji = std::min(jj, last);
    tl.step[i] = static_cast<int>(ji);
    const double tau = ti - a.start[ji];
    double sl;
    if (tau < a.ss[ji] - kEpsS) {
      tl.phase[i] = SINGLE;
      tl.slope_rad[i] = a.slope[ji];
      tl.tilted = tl.tilted || a.slope[ji] != 0.0;
      sl = 0.0;
    } else {
      tl.phase[i] = a.transition_phase[ji];
      tl.flight[static_cast<std::size_t>(i)] = a.transition_phase[ji] == FLIGHT;
      sl = std::min(std::max((tau - a.ss[ji]) * a.inv_tr[ji], 0.0), 1.0);
    }
    tl.slide[i] = sl;
    tl.z_mc_m[i] = a.z[ji] + sl * a.dz[ji];
    tl.h_m[i] = a.h[ji] + sl * a.dh[ji];
    tl.yaw_rad[i] = a.yaw[ji] + sl * a.dyaw[ji];
  }
  const int j0 = tl.step[0];
  const double end = tl.phase[0] == SINGLE ? a.start[j0] + a.ss[j0] : a.start[j0] + a.ss[j0] + a.tr[j0];
  tl.time_left_s = std::max(end - t_k_s, 0.0);
  return tl;
}

}  // namespace ismpc::mpc
