// The chest lean of a crouch (crouch.hpp), as ismpc/fmus/kinematics/crouch.py.
#include "ismpc/kinematics/crouch.hpp"

#include <algorithm>
#include <string>

namespace ismpc::kinematics {

void validate(const CrouchLean& lean) {
  if (!(lean.start_m > lean.full_m) || !(lean.max_rad >= 0.0))
    throw ConfigError("crouch lean: need start_m > full_m and max_rad >= 0, got start_m = " +
                      std::to_string(lean.start_m) + ", full_m = " + std::to_string(lean.full_m) +
                      ", max_rad = " + std::to_string(lean.max_rad));
}

double lean_rad(const CrouchLean& lean, double h_m) {
  if (h_m >= lean.start_m) return 0.0;
  if (h_m <= lean.full_m) return lean.max_rad;
  return lean.max_rad * (lean.start_m - h_m) / (lean.start_m - lean.full_m);
}

double plan_height_m(const Plan& plan, int step_index, double t_s) {
  const auto& steps = plan.footsteps;
  const int n = static_cast<int>(steps.size());
  const int j = std::min(std::max(step_index, 0), n - 1);
  const Footstep& step = steps[j];
  if (j + 1 >= n || step.transition_s <= 0.0) return step.com_height_m;
  double slide = (t_s - step.start_s - step.single_support_s) / step.transition_s;
  slide = std::min(std::max(slide, 0.0), 1.0);
  return step.com_height_m + slide * (steps[j + 1].com_height_m - step.com_height_m);
}

}  // namespace ismpc::kinematics
