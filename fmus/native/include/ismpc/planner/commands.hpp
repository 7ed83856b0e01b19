// Velocity command schedule, piecewise constant in time, in the robot's heading frame; the
// commands received so far by an online planner (ismpc/fmus/planner/commands.py, online.py).
#pragma once

#include <optional>
#include <vector>

namespace ismpc::planner {

// A command that holds from t_s until the next one; com_height_m none: the planner's default.
struct VelocityCommand {
  double t_s = 0, vx_mps = 0, vy_mps = 0, yaw_rate_radps = 0;
  std::optional<double> com_height_m;

  double speed_mps() const;                                // |(vx, vy)|: the v of section 6
  bool same_motion(const VelocityCommand& other) const;    // equal but for the times
};

// Commands with strictly increasing t_s; at(t) is the last one with t_s <= t (the first one
// before it). ConfigError names a bad entry.
class CommandSchedule {
 public:
  explicit CommandSchedule(std::vector<VelocityCommand> commands);
  const VelocityCommand& at(double t_s) const;
  // at(t_s) with the horizontal velocity (vx, vy) rate limited: from the first command it moves
  // toward each command in turn by at most max_accel_mps2 (0: no limit, at(t_s) itself).
  // The yaw rate and the CoM height are at(t_s)'s.
  VelocityCommand limited_at(double t_s, double max_accel_mps2) const;
  const std::vector<VelocityCommand>& commands() const { return commands_; }

 private:
  std::vector<VelocityCommand> commands_;
};

// The commands received so far; a command that differs from the last one starts when received.
class ReceivedCommands {
 public:
  explicit ReceivedCommands(const VelocityCommand& first);
  bool receive(const VelocityCommand& command);  // true: a new command
  const CommandSchedule& schedule() const { return schedule_; }

 private:
  std::vector<VelocityCommand> commands_;
  CommandSchedule schedule_;
};

}  // namespace ismpc::planner
