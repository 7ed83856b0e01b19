#include "ismpc/planner/commands.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "ismpc/common/plan.hpp"

namespace ismpc::planner {

double VelocityCommand::speed_mps() const { return std::hypot(vx_mps, vy_mps); }

bool VelocityCommand::same_motion(const VelocityCommand& o) const {
  return vx_mps == o.vx_mps && vy_mps == o.vy_mps && yaw_rate_radps == o.yaw_rate_radps &&
         com_height_m == o.com_height_m;
}

CommandSchedule::CommandSchedule(std::vector<VelocityCommand> commands)
    : commands_(std::move(commands)) {
  if (commands_.empty())
    throw ConfigError("a command schedule needs at least one command (e.g. {t_s: 0.0, vx_mps: 0.3})");
  for (std::size_t i = 0; i < commands_.size(); ++i) {
    const VelocityCommand& c = commands_[i];
    std::ostringstream where;
    where.precision(17);
    where << "command[" << i << "]";
    if (!(std::isfinite(c.t_s) && std::isfinite(c.vx_mps) && std::isfinite(c.vy_mps) &&
          std::isfinite(c.yaw_rate_radps)))
      throw ConfigError(where.str() + ": values must be finite numbers");
    if (c.com_height_m && !(*c.com_height_m > 0))
      throw ConfigError(where.str() + ".com_height_m must be positive");
    if (i > 0 && !(c.t_s > commands_[i - 1].t_s)) {
      where << ".t_s = " << c.t_s << " must be greater than command[" << i - 1
            << "].t_s = " << commands_[i - 1].t_s << ": commands must be in increasing time order";
      throw ConfigError(where.str());
    }
  }
}

const VelocityCommand& CommandSchedule::at(double t_s) const {
  // bisect_right over the times, with a 1e-9 s tolerance
  const double t = t_s + 1e-9;
  auto it = std::upper_bound(commands_.begin(), commands_.end(), t,
                             [](double value, const VelocityCommand& c) { return value < c.t_s; });
  const std::ptrdiff_t i = (it - commands_.begin()) - 1;
  return commands_[static_cast<std::size_t>(std::max<std::ptrdiff_t>(i, 0))];
}

VelocityCommand CommandSchedule::limited_at(double t_s, double max_accel_mps2) const {
  VelocityCommand out = at(t_s);
  if (!(max_accel_mps2 > 0)) return out;
  const double t = t_s + 1e-9;  // at()'s tolerance
  double vx = commands_[0].vx_mps, vy = commands_[0].vy_mps;
  for (std::size_t i = 1; i < commands_.size() && commands_[i].t_s <= t; ++i) {
    const bool superseded = i + 1 < commands_.size() && commands_[i + 1].t_s <= t;
    const double until_s = superseded ? commands_[i + 1].t_s : t_s;
    const double reach_mps = max_accel_mps2 * std::max(0.0, until_s - commands_[i].t_s);
    const double dx = commands_[i].vx_mps - vx, dy = commands_[i].vy_mps - vy;
    const double gap_mps = std::hypot(dx, dy);
    if (gap_mps <= reach_mps) {
      vx = commands_[i].vx_mps;
      vy = commands_[i].vy_mps;
    } else {
      vx += dx * reach_mps / gap_mps;
      vy += dy * reach_mps / gap_mps;
    }
  }
  out.vx_mps = vx;
  out.vy_mps = vy;
  return out;
}

ReceivedCommands::ReceivedCommands(const VelocityCommand& first)
    : commands_{first}, schedule_(commands_) {}

bool ReceivedCommands::receive(const VelocityCommand& command) {
  const VelocityCommand& last = commands_.back();
  if (command.same_motion(last)) return false;
  if (command.t_s <= last.t_s + 1e-12)  // a schedule's times increase strictly
    commands_.back() = command;
  else
    commands_.push_back(command);
  schedule_ = CommandSchedule(commands_);
  return true;
}

}  // namespace ismpc::planner
