#include "ismpc/planner/velocity_planner.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "ismpc/planner/com_height.hpp"

namespace ismpc::planner {

namespace {

constexpr std::size_t kMaxFootsteps = 10000;
constexpr double kEpsS = 1e-9;

double sinc(double x) { return std::abs(x) < 1e-12 ? 1.0 : std::sin(x) / x; }

}  // namespace

VelocityPlanner::VelocityPlanner(PlannerParams params, const Terrain& terrain)
    : params_(params), elevation_(terrain) {
  params_.validate();
}

double VelocityPlanner::nominal_com_height_m(const VelocityCommand& command) const {
  return command.com_height_m ? *command.com_height_m : params_.com_height_m;
}

Plan VelocityPlanner::plan_from_standing(double t_s, const StartFeet& start,
                                         const CommandSchedule& commands) {
  const Footstep stance =
      stance_footstep(t_s, start, elevation_, params_, nominal_com_height_m(commands.at(t_s)));
  return plan(t_s, {stance}, commands);
}

Plan VelocityPlanner::plan(double t_s, const std::vector<Footstep>& fixed,
                           const CommandSchedule& commands) {
  if (fixed.empty())
    throw PlanError("plan() needs the current support footstep (pass the footstep the robot stands on)");
  if (fixed.front().start_s > t_s + kEpsS || t_s > fixed.back().end_s() + kEpsS) {
    char text[256];
    std::snprintf(text, sizeof text,
                  "the support footsteps span [%.4f, %.4f] s, which does not contain t_s = %.4f s: "
                  "pass the footsteps on the ground at t_s",
                  fixed.front().start_s, fixed.back().end_s(), t_s);
    throw PlanError(text);
  }
  const double horizon_end_s = t_s + params_.preview_horizon_s;
  std::vector<Footstep> steps(fixed);
  std::vector<double> nominal;
  for (const Footstep& f : fixed) nominal.push_back(f.com_height_m);
  std::vector<std::pair<std::size_t, TerrainStop>> stops;
  std::optional<std::size_t> keep;
  const std::size_t margin = static_cast<std::size_t>(params_.overhang_margin_steps);
  while (!keep || steps.size() < *keep + margin) {
    if (steps.size() >= kMaxFootsteps)
      throw PlanError("more than 10000 footsteps in the preview horizon: check "
                      "planner.preview_horizon_s and the step timing parameters");
    double h_m = 0;
    std::optional<TerrainStop> stop;
    Footstep footstep = next_footstep(steps.back(), commands, h_m, stop);
    if (stop) stops.emplace_back(steps.size(), *stop);
    steps.push_back(footstep);
    nominal.push_back(h_m);
    if (!keep && footstep.start_s > horizon_end_s) keep = steps.size();
  }
  stops_.clear();
  for (const auto& [j, stop] : stops)
    if (j < *keep) stops_.push_back(stop);
  const std::vector<double> heights = com_heights_m(steps, nominal, elevation_, params_);
  std::vector<Footstep> planned(steps.begin(), steps.begin() + *keep);
  for (std::size_t j = fixed.size(); j < planned.size(); ++j) planned[j].com_height_m = heights[j];
  return Plan(std::move(planned));
}

Footstep VelocityPlanner::next_footstep(const Footstep& prev, const CommandSchedule& commands,
                                        double& h_m, std::optional<TerrainStop>& stop) const {
  const PlannerParams& p = params_;
  const double start_s = prev.end_s();
  const VelocityCommand command = commands.limited_at(start_s, p.max_command_accel_mps2);
  const StepTiming timing = step_timing(command.speed_mps(), p);  // T, L, mode of section 6
  h_m = nominal_com_height_m(command);
  stop.reset();
  if (prev.side == Side::both)
    return foot_footstep(prev, p.first_support_side, elevation_, p, start_s, timing.single_support_s,
                         timing.transition_s, Mode::walk, h_m);
  const Side side = other_side(prev.side);
  double yaw_rad = 0;
  const Point xy = stride_target(prev, side, commands.limited_at(prev.start_s, p.max_command_accel_mps2),
                                 yaw_rad, stop);
  const Surface* surface = elevation_.footprint_surface(xy[0], xy[1], yaw_rad, foot_size_m(p));
  Footstep f;
  f.x_m = xy[0];
  f.y_m = xy[1];
  f.z_m = surface ? surface->height_at_m(xy[0]) : elevation_.height_at_m(xy[0], xy[1]);
  f.yaw_rad = yaw_rad;
  f.start_s = start_s;
  f.single_support_s = timing.single_support_s;
  f.transition_s = timing.transition_s;
  f.mode = timing.mode;
  f.com_height_m = h_m;
  f.side = side;
  f.region = elevation_.footstep_region(xy[0], xy[1], yaw_rad, foot_size_m(p));
  f.slope_rad = surface ? surface->slope_rad : elevation_.slope_at_rad(xy[0], xy[1]);
  return f;
}

Point VelocityPlanner::stride_target(const Footstep& prev, Side side, const VelocityCommand& command,
                                     double& yaw_rad, std::optional<TerrainStop>& stop) const {
  const PlannerParams& p = params_;
  const FootSize foot = foot_size_m(p);
  const double duration_s = prev.single_support_s + prev.transition_s;
  double dx_m = command.vx_mps * duration_s, dy_m = command.vy_mps * duration_s;  // L = v T
  const double length_m = std::hypot(dx_m, dy_m);
  if (prev.mode == Mode::walk && length_m > p.L_max_m) {
    dx_m = dx_m * p.L_max_m / length_m;
    dy_m = dy_m * p.L_max_m / length_m;
  }
  const double dyaw_rad = command.yaw_rate_radps * duration_s;
  yaw_rad = prev.yaw_rad + dyaw_rad;
  const Point centre = centre_of_foot_m(prev.x_m, prev.y_m, prev.yaw_rad, prev.side, p.foot_distance_m);
  // chord of the centre line's arc: heading at mid-turn, length v T sinc(yaw_rate T / 2)
  const double chord_heading = prev.yaw_rad + 0.5 * dyaw_rad;
  const double k = sinc(0.5 * dyaw_rad);
  const double c = std::cos(chord_heading), s = std::sin(chord_heading);
  const double nx_m = centre[0] + k * (c * dx_m - s * dy_m);
  const double ny_m = centre[1] + k * (s * dx_m + c * dy_m);
  Point xy = foot_of_centre_m(nx_m, ny_m, yaw_rad, side, p.foot_distance_m);
  const Point back = foot_of_centre_m(centre[0], centre[1], yaw_rad, side, p.foot_distance_m);
  const Point target = xy;
  stop.reset();
  if (!elevation_.fits(xy[0], xy[1], yaw_rad, foot)) {
    // section 6: translate the footstep back toward the previous one until it fits
    const auto fitted = elevation_.fit_toward(xy[0], xy[1], yaw_rad, back, foot);
    Point b = fitted ? *fitted : back;
    const double stride_m = std::hypot(xy[0] - back[0], xy[1] - back[1]);
    // moved back to (almost) no stride at a patch edge (a riser shorter than the foot): stepping
    // back would stand still for ever, so take the nearest fit ahead, at most L_max further
    if (stride_m > 1e-6 && std::hypot(b[0] - back[0], b[1] - back[1]) < 0.5 * stride_m) {
      const double ux = (xy[0] - back[0]) / stride_m, uy = (xy[1] - back[1]) / stride_m;
      const Point ahead{xy[0] + ux * p.L_max_m, xy[1] + uy * p.L_max_m};
      if (const auto forward = elevation_.fit_toward(xy[0], xy[1], yaw_rad, ahead, foot)) b = *forward;
    }
    xy = b;
    const bool stayed = std::hypot(xy[0] - back[0], xy[1] - back[1]) < 1e-6;
    if (stayed && stride_m > 1e-6 && elevation_.surface_at(target[0], target[1]) == nullptr)
      stop = TerrainStop{StopKind::gap, target[0], target[1]};  // no ground ahead
  }
  if (const auto refused = footstep_stop(prev, xy[0], xy[1], yaw_rad, elevation_, p)) {
    // terrain the robot cannot take: stop before it
    xy = last_admissible_m(prev, xy, back, yaw_rad, elevation_, p);
    stop = refused;
  }
  return xy;
}

OnlinePlanner::OnlinePlanner(VelocityPlanner planner, double t0_s, const StartFeet& start,
                             const VelocityCommand& first)
    : planner_(std::move(planner)),
      commands_(first),
      plan_(planner_.plan_from_standing(t0_s, start, commands_.schedule())) {}

const Plan& OnlinePlanner::replan(double t_s, const MoveFeet& move_support) {
  const std::size_t j = current_index(plan_, t_s);
  const std::size_t end = j + support_at(plan_, t_s).size();
  const std::size_t history = static_cast<std::size_t>(planner_.params().overhang_margin_steps);
  const std::size_t first = j > history ? j - history : 0;
  const auto& steps = plan_.footsteps;
  std::vector<Footstep> kept(steps.begin() + first, steps.begin() + j);
  const std::vector<Footstep> support =
      move_support(std::vector<Footstep>(steps.begin() + j, steps.begin() + end));
  kept.insert(kept.end(), support.begin(), support.end());
  plan_ = planner_.plan(t_s, kept, commands_.schedule());
  return plan_;
}

std::optional<TerrainStop> OnlinePlanner::terrain_stop() const {
  if (planner_.stops().empty()) return std::nullopt;
  return planner_.stops().front();
}

}  // namespace ismpc::planner
