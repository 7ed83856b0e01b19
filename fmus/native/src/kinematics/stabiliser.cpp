// The running stance stabiliser (stabiliser.hpp), as ismpc/fmus/kinematics/stabiliser.py.
#include "ismpc/kinematics/stabiliser.hpp"

#include <cmath>
#include <string>

#include "ismpc/common/plan.hpp"

namespace ismpc::kinematics {

void validate(const RunStabiliser& s) {
  if (!(s.zmp_gain_per_s >= 0.0 && s.leak_s > 0.0 && s.max_offset_m >= 0.0))
    throw ConfigError("the running stabiliser needs zmp_gain_per_s >= 0, leak_s > 0 and max_offset_m >= 0, got "
                      "zmp_gain_per_s = " + std::to_string(s.zmp_gain_per_s) + ", leak_s = " +
                      std::to_string(s.leak_s) + ", max_offset_m = " + std::to_string(s.max_offset_m));
}

Eigen::Vector2d offset_rate(const RunStabiliser& s, const Eigen::Vector2d& offset_m,
                            const std::optional<SupportFeedback>& feedback) {
  const Eigen::Vector2d rate = -offset_m / s.leak_s;
  if (!feedback || !(feedback->cop_m.head<2>().allFinite() && feedback->zmp_ref_m.head<2>().allFinite()))
    return rate;
  const SupportFeedback& f = *feedback;
  const Eigen::Vector2d error =
      (f.cop_m.head<2>() - f.com_position_m.head<2>()) - (f.zmp_ref_m.head<2>() - f.com_ref_position_m.head<2>());
  return rate + s.zmp_gain_per_s * error;
}

Eigen::Vector2d offset_step(const RunStabiliser& s, const Eigen::Vector2d& offset_m,
                            const std::optional<SupportFeedback>& feedback, double delta_s) {
  const Eigen::Vector2d offset = offset_m + delta_s * offset_rate(s, offset_m, feedback);
  const double norm = std::hypot(offset[0], offset[1]);
  return norm <= s.max_offset_m ? offset : Eigen::Vector2d(offset * (s.max_offset_m / norm));
}

}  // namespace ismpc::kinematics
