// Footstep plans: what the planner produces and the MPC and kinematics consume.
//
// The C++ twin of ismpc/fmus/common/plan.py (its docstring has the timing convention): step j
// starts at start_s with a single support of single_support_s on footstep j, then a transition
// of transition_s toward footstep j + 1, a double support (walk) or a flight (run).
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace ismpc {

// Every error of the cores: what was wrong and how to fix it.
struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
struct PlanError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

enum class Mode { walk = 0, run = 1 };
enum class Side { both = 0, left = 1, right = 2 };  // the FMI codes of plan[i].side

const char* mode_name(Mode mode);
const char* side_name(Side side);

// Axis-aligned region (world frame, m) where a footstep centre may be placed, eq. (14).
struct Region {
  double x_min_m, x_max_m, y_min_m, y_max_m;
};

// One footstep of the plan and the step that starts on it.
struct Footstep {
  double x_m = 0, y_m = 0, z_m = 0, yaw_rad = 0;
  double start_s = 0;           // t_s^j: start of the single support on this footstep
  double single_support_s = 0;  // T_ss^j
  double transition_s = 0;      // double support (walk) or flight (run) after it
  Mode mode = Mode::walk;       // how the robot reaches footstep j + 1
  double com_height_m = 0;      // h^j: reference CoM height over the ZMP during this step
  Side side = Side::both;
  std::optional<Region> region;  // ground patch region of eq. (14); none: unconstrained
  double slope_rad = 0;          // pitch of the ground under it (ramp), rising along +x

  double end_s() const { return start_s + single_support_s + transition_s; }
};

// A footstep plan; footsteps[0] is the current support. Steps follow each other without gaps.
struct Plan {
  std::vector<Footstep> footsteps;

  explicit Plan(std::vector<Footstep> steps);
};

}  // namespace ismpc
