// Swing foot trajectories (swing.hpp), the same operations in the same order as
// ismpc/fmus/kinematics/swing.py.
#include "ismpc/kinematics/swing.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "ismpc/common/plan.hpp"

namespace ismpc::kinematics {

namespace {

// Below this remaining time a retarget cannot be followed smoothly: the trajectory jumps to the
// new target (the MPC's swing foot constraint, eq. (16), keeps such late changes small).
constexpr double kMinRetargetS = 1e-4;
// Near a riser the apex may come earlier than half-way (these parts of the swing are tried).
constexpr double kEarlyApexFractions[] = {0.4, 0.3};
// A running swing's toe-down pitch: reached by this part of the swing, the landing pitch by the next.
constexpr double kToeDownUntil = 0.3;
constexpr double kPitchSetBy = 0.8;
constexpr int kAxes[4] = {0, 1, 3, 4};  // the pose entries of SwingTrajectory::axes

std::string number(double value, int decimals = -1) {
  std::ostringstream out;
  if (decimals >= 0) out.setf(std::ios::fixed), out.precision(decimals);
  out << value;
  return out.str();
}

Piecewise single(const Quintic& q) { return Piecewise{{q}}; }

// angle + 2 pi k closest to reference (yaw interpolation takes the short way round)
double unwrap_near(double angle_rad, double reference_rad) {
  return reference_rad + std::remainder(angle_rad - reference_rad, 2.0 * M_PI);
}

// The slope axis of a running swing from state at t_s: toe-down until kToeDownUntil of the swing,
// at goal_rad from kPitchSetBy of it (or the end of the horizontal motion, if sooner).
Piecewise toe_down_slope(const SwingTrajectory& tr, double t_s, double move_end_s, double touchdown_s,
                         const AxisSample& state, double goal_rad) {
  const double span_s = touchdown_s - tr.liftoff_s;
  const double set_s = std::max(std::min(tr.liftoff_s + kPitchSetBy * span_s, move_end_s), t_s);
  const double down_s = std::min(tr.liftoff_s + kToeDownUntil * span_s, set_s);
  if (t_s >= down_s) return single(quintic(t_s, set_s, state, {goal_rad, 0.0, 0.0}));
  const double down_rad = std::min({tr.liftoff_slope_rad, goal_rad, 0.0}) - tr.toe_down_rad;
  return Piecewise{{quintic(t_s, down_s, state, {down_rad, 0.0, 0.0}),
                    quintic(down_s, set_s, {down_rad, 0.0, 0.0}, {goal_rad, 0.0, 0.0})}};
}

SwingTrajectory replan(SwingTrajectory tr, double t_s, const Vector5d& pose, const Vector5d& velocity,
                       const Vector5d& acceleration, const FootPose& target, double touchdown_s,
                       double liftoff_ground_z_m) {
  Vector5d goal = pose_array(target);
  goal[3] = unwrap_near(goal[3], pose[3]);
  if (touchdown_s - t_s < kMinRetargetS) {
    for (int i = 0; i < 4; ++i) tr.axes[i] = single(quintic(t_s, t_s, {}, {goal[kAxes[i]], 0, 0}));
    tr.rise = tr.fall = quintic(t_s, t_s, {}, {goal[2], 0, 0});
    tr.apex_s = t_s;
    tr.touchdown_s = std::max(touchdown_s, t_s);
    tr.target = target;
    return tr;
  }
  double apex_z_m = std::max(liftoff_ground_z_m, goal[2]) + tr.apex_height_m;
  // never lower an apex still ahead: the clearance planned at lift-off is kept
  apex_z_m = std::max({apex_z_m, tr.apex_z_m, pose[2]});
  const AxisSample z_state{pose[2], velocity[2], acceleration[2]};
  const AxisSample landing{goal[2], tr.landing_velocity_z_mps, 0.0};
  double apex_s = tr.apex_s;
  if (!(t_s < apex_s && apex_s < touchdown_s))
    // apex already passed (or pushed past the new touchdown): only the descent is left
    apex_s = t_s >= tr.apex_s ? t_s : 0.5 * (t_s + touchdown_s);
  Quintic rise, fall;
  if (apex_s > t_s) {
    rise = quintic(t_s, apex_s, z_state, {apex_z_m, 0, 0});
    fall = quintic(apex_s, touchdown_s, {apex_z_m, 0, 0}, landing);
  } else {
    rise = quintic(t_s, t_s, {}, {pose[2], 0, 0});
    fall = quintic(t_s, touchdown_s, z_state, landing);
  }
  double move_start_s = t_s, move_end_s = touchdown_s;
  if (tr.clearance) {
    auto z_at = [&](double t) { return (t < apex_s ? rise : fall).sample(t).p; };
    std::tie(move_start_s, move_end_s) = tr.clearance->move_window(
        t_s, touchdown_s, {pose[0], pose[1], pose[3]}, {goal[0], goal[1], goal[3]}, liftoff_ground_z_m, z_at);
    bool moving = false;
    for (int i : kAxes) moving = moving || std::abs(velocity[i]) > 1e-9;
    if (moving) move_start_s = t_s;  // already moving: keep going (C2), only the end may come earlier
  }
  if (move_start_s > t_s) {  // at rest horizontally until the window opens
    for (int i = 0; i < 4; ++i)
      tr.axes[i] = single(quintic(move_start_s, move_end_s, {pose[kAxes[i]], 0, 0}, {goal[kAxes[i]], 0, 0}));
  } else {
    for (int i = 0; i < 4; ++i) {
      const int k = kAxes[i];
      tr.axes[i] = single(quintic(t_s, move_end_s, {pose[k], velocity[k], acceleration[k]}, {goal[k], 0, 0}));
    }
    if (tr.toe_down_rad > 0.0)
      tr.axes[3] = toe_down_slope(tr, t_s, move_end_s, touchdown_s, {pose[4], velocity[4], acceleration[4]}, goal[4]);
  }
  tr.apex_s = apex_s, tr.touchdown_s = touchdown_s, tr.apex_z_m = apex_z_m, tr.target = target;
  tr.rise = rise, tr.fall = fall, tr.move_start_s = move_start_s, tr.move_end_s = move_end_s;
  return tr;
}

}  // namespace

Eigen::Matrix3d sole_rotation(double yaw_rad, double slope_rad) {
  const double cy = std::cos(yaw_rad), sy = std::sin(yaw_rad);
  const double cs = std::cos(-slope_rad), ss = std::sin(-slope_rad);
  Eigen::Matrix3d r_y, r_z;
  r_y << cs, 0.0, ss, 0.0, 1.0, 0.0, -ss, 0.0, cs;
  r_z << cy, -sy, 0.0, sy, cy, 0.0, 0.0, 0.0, 1.0;
  return r_y * r_z;
}

Vector5d pose_array(const FootPose& p) {
  Vector5d v;
  v << p.x_m, p.y_m, p.z_m, p.yaw_rad, p.slope_rad;
  return v;
}

FootPose pose_of(const Vector5d& v) { return FootPose{v[0], v[1], v[2], v[3], v[4]}; }

AxisSample Quintic::sample(double t_s) const {
  const auto& c = coeffs;
  const double duration_s = t1_s - t0_s;
  if (duration_s <= 0.0 || t_s >= t1_s) {
    double sum = 0.0;
    for (double ck : c) sum += ck;
    return {sum, 0.0, 0.0};
  }
  if (t_s <= t0_s) return {c[0], c[1] / duration_s, 2 * c[2] / (duration_s * duration_s)};
  const double tau = (t_s - t0_s) / duration_s;
  const double p = ((((c[5] * tau + c[4]) * tau + c[3]) * tau + c[2]) * tau + c[1]) * tau + c[0];
  const double dp = (((5 * c[5] * tau + 4 * c[4]) * tau + 3 * c[3]) * tau + 2 * c[2]) * tau + c[1];
  const double ddp = ((20 * c[5] * tau + 12 * c[4]) * tau + 6 * c[3]) * tau + 2 * c[2];
  return {p, dp / duration_s, ddp / (duration_s * duration_s)};
}

Quintic quintic(double t0_s, double t1_s, const AxisSample& start, const AxisSample& end) {
  const double duration_s = t1_s - t0_s;
  if (duration_s <= 0.0) return Quintic{t0_s, t0_s, {end.p, 0.0, 0.0, 0.0, 0.0, 0.0}};
  const double d2 = duration_s * duration_s;
  const double c0 = start.p, c1 = start.v * duration_s, c2 = 0.5 * start.a * d2;
  // end conditions in normalised time tau = 1
  const double r0 = end.p - (c0 + c1 + c2);
  const double r1 = end.v * duration_s - (c1 + 2 * c2);
  const double r2 = end.a * d2 - 2 * c2;
  const double c3 = 10 * r0 - 4 * r1 + 0.5 * r2;
  const double c4 = -15 * r0 + 7 * r1 - r2;
  const double c5 = 6 * r0 - 3 * r1 + 0.5 * r2;
  return Quintic{t0_s, t1_s, {c0, c1, c2, c3, c4, c5}};
}

AxisSample Piecewise::sample(double t_s) const {
  for (size_t i = 0; i + 1 < parts.size(); ++i)
    if (t_s < parts[i].t1_s) return parts[i].sample(t_s);
  return parts.back().sample(t_s);
}

SwingSample SwingTrajectory::sample(double t_s) const {
  AxisSample rows[5];
  rows[0] = axes[0].sample(t_s);
  rows[1] = axes[1].sample(t_s);
  rows[2] = t_s < apex_s ? rise.sample(t_s) : fall.sample(t_s);
  rows[3] = axes[2].sample(t_s);
  rows[4] = axes[3].sample(t_s);
  SwingSample s;
  Vector5d p;
  for (int i = 0; i < 5; ++i) {
    p[i] = rows[i].p;
    s.velocity[i] = rows[i].v;
    s.acceleration[i] = rows[i].a;
  }
  s.pose = pose_of(p);
  return s;
}

SwingTrajectory plan_swing(const FootPose& liftoff, const FootPose& target, double liftoff_s, double touchdown_s,
                           double apex_height_m, const SoleClearance* clearance, double liftoff_velocity_z_mps,
                           double landing_velocity_z_mps, double toe_down_rad) {
  if (liftoff_velocity_z_mps < 0.0)
    throw PlanError("lift-off velocity " + number(liftoff_velocity_z_mps) +
                    " m/s points into the ground: give >= 0");
  if (landing_velocity_z_mps > 0.0)
    throw PlanError("landing velocity " + number(landing_velocity_z_mps) +
                    " m/s points away from the ground: give <= 0");
  if (!(touchdown_s >= liftoff_s))
    throw PlanError("swing touchdown at " + number(touchdown_s, 4) + " s precedes lift-off at " +
                    number(liftoff_s, 4) + " s: the plan's step timing must increase");
  if (apex_height_m < 0.0)
    throw PlanError("swing apex height " + number(apex_height_m) + " m is negative: give a height >= 0 m");
  if (toe_down_rad < 0.0)
    throw PlanError("swing toe-down pitch " + number(toe_down_rad) + " rad is negative: give >= 0");
  const Vector5d rest = Vector5d::Zero();
  Vector5d start_velocity = Vector5d::Zero();
  start_velocity[2] = liftoff_velocity_z_mps;
  SwingTrajectory tr;
  tr.liftoff_s = liftoff_s;
  tr.apex_s = 0.5 * (liftoff_s + touchdown_s);
  tr.touchdown_s = touchdown_s;
  tr.apex_height_m = apex_height_m;
  tr.liftoff_z_m = tr.apex_z_m = liftoff.z_m;
  tr.target = liftoff;
  tr.rise = tr.fall = quintic(liftoff_s, liftoff_s, {}, {liftoff.z_m, 0, 0});
  tr.clearance = clearance;
  tr.landing_velocity_z_mps = landing_velocity_z_mps;
  tr.liftoff_slope_rad = liftoff.slope_rad;
  tr.toe_down_rad = toe_down_rad;
  const Vector5d start = pose_array(liftoff);
  SwingTrajectory best = replan(tr, liftoff_s, start, start_velocity, rest, target, touchdown_s, liftoff.z_m);
  if (clearance && !clearance->level()) {
    const double duration_s = touchdown_s - liftoff_s;
    for (double fraction : kEarlyApexFractions) {
      SwingTrajectory early_start = tr;
      early_start.apex_s = liftoff_s + fraction * duration_s;
      SwingTrajectory early =
          replan(early_start, liftoff_s, start, start_velocity, rest, target, touchdown_s, liftoff.z_m);
      if (early.move_end_s - early.move_start_s > best.move_end_s - best.move_start_s + 0.02 * duration_s)
        best = early;
    }
  }
  return best;
}

SwingTrajectory retarget_swing(const SwingTrajectory& tr, double t_s, const FootPose& target,
                               std::optional<double> touchdown_s) {
  const SwingSample now = tr.sample(t_s);
  return replan(tr, t_s, pose_array(now.pose), now.velocity, now.acceleration, target,
                touchdown_s ? *touchdown_s : tr.touchdown_s, tr.liftoff_z_m);
}

}  // namespace ismpc::kinematics
