// Velocity-driven footstep planner (paper section 6), replanned from where the feet landed;
// the C++ twin of ismpc/fmus/planner/velocity_planner.py and online.py (their docstrings have
// the rules: step timing from the command, strides along the chord of the centre line's arc,
// footsteps moved back to fit one ground surface, terrain stops, CoM height under overhangs).
#pragma once

#include <optional>
#include <vector>

#include "ismpc/common/plan.hpp"
#include "ismpc/common/terrain.hpp"
#include "ismpc/planner/commands.hpp"
#include "ismpc/planner/elevation.hpp"
#include "ismpc/planner/params.hpp"
#include "ismpc/planner/reach.hpp"
#include "ismpc/planner/stance.hpp"
#include "ismpc/planner/window.hpp"

namespace ismpc::planner {

class VelocityPlanner {
 public:
  VelocityPlanner(PlannerParams params, const Terrain& terrain);

  // Plan for a robot standing at `start` at t_s: stance, first support foot, steps.
  Plan plan_from_standing(double t_s, const StartFeet& start, const CommandSchedule& commands);
  // Plan from the footsteps on the ground at t_s (kept verbatim), covering the preview horizon.
  Plan plan(double t_s, const std::vector<Footstep>& support, const CommandSchedule& commands);

  const PlannerParams& params() const { return params_; }
  const ElevationMap& elevation() const { return elevation_; }
  // The footsteps of the last plan that the terrain refused, first first.
  const std::vector<TerrainStop>& stops() const { return stops_; }

 private:
  double nominal_com_height_m(const VelocityCommand& command) const;
  Footstep next_footstep(const Footstep& prev, const CommandSchedule& commands, double& h_m,
                         std::optional<TerrainStop>& stop) const;
  Point stride_target(const Footstep& prev, Side side, const VelocityCommand& command,
                      double& yaw_rad, std::optional<TerrainStop>& stop) const;

  PlannerParams params_;
  ElevationMap elevation_;
  std::vector<TerrainStop> stops_;
};

// A velocity-driven plan replanned online from the feet on the ground, with the commands
// received so far; keeps the overhang_margin_steps footsteps walked before the support.
class OnlinePlanner {
 public:
  OnlinePlanner(VelocityPlanner planner, double t0_s, const StartFeet& start,
                const VelocityCommand& first);

  void receive(const VelocityCommand& command) { commands_.receive(command); }
  // Replan at t_s; move_support maps the support footsteps to where they landed.
  const Plan& replan(double t_s, const MoveFeet& move_support);
  const Plan& plan() const { return plan_; }
  // The first footstep of the current plan that the terrain refused; none.
  std::optional<TerrainStop> terrain_stop() const;

 private:
  VelocityPlanner planner_;
  ReceivedCommands commands_;
  Plan plan_;
};

}  // namespace ismpc::planner
