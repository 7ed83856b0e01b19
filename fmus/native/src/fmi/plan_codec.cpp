#include "ismpc/fmi/plan_codec.hpp"

namespace ismpc::fmi {

const std::pair<const char*, Type> kPlanFields[kPlanFieldCount] = {
    {"x_m", Type::real}, {"y_m", Type::real}, {"z_m", Type::real}, {"yaw_rad", Type::real},
    {"start_s", Type::real}, {"single_support_s", Type::real}, {"transition_s", Type::real},
    {"mode", Type::integer}, {"com_height_m", Type::real}, {"side", Type::integer},
    {"has_region", Type::boolean}, {"region_x_min_m", Type::real}, {"region_x_max_m", Type::real},
    {"region_y_min_m", Type::real}, {"region_y_max_m", Type::real}, {"slope_rad", Type::real}};

void add_plan_variables(std::vector<Variable>& out, Causality causality) {
  out.push_back({"plan_count", Type::integer, causality, 0, ""});
  for (int i = 0; i < kPlanSize; ++i)
    for (const auto& [field, type] : kPlanFields)
      out.push_back({"plan[" + std::to_string(i) + "]." + field, type, causality, 0, ""});
}

void encode_footstep(const Footstep& f, double* v) {
  const Region r = f.region.value_or(Region{0, 0, 0, 0});
  const double all[kPlanFieldCount] = {f.x_m, f.y_m, f.z_m, f.yaw_rad, f.start_s, f.single_support_s,
                                       f.transition_s, static_cast<double>(f.mode), f.com_height_m,
                                       static_cast<double>(f.side), f.region ? 1.0 : 0.0,
                                       r.x_min_m, r.x_max_m, r.y_min_m, r.y_max_m, f.slope_rad};
  for (int k = 0; k < kPlanFieldCount; ++k) v[k] = all[k];
}

Plan decode_plan(int count, const double* values) {
  if (count < 1 || count > kPlanSize)
    throw PlanError("plan_count = " + std::to_string(count) + ": it must be between 1 and " +
                    std::to_string(kPlanSize) + " (set the plan inputs)");
  std::vector<Footstep> steps;
  for (int i = 0; i < count; ++i) {
    const double* v = values + i * kPlanFieldCount;
    const std::string at = "plan[" + std::to_string(i) + "].";
    Footstep f;
    f.x_m = v[0]; f.y_m = v[1]; f.z_m = v[2]; f.yaw_rad = v[3]; f.start_s = v[4];
    f.single_support_s = v[5]; f.transition_s = v[6]; f.com_height_m = v[8]; f.slope_rad = v[15];
    const int mode = static_cast<int>(v[7]), side = static_cast<int>(v[9]);
    if (mode != 0 && mode != 1)
      throw PlanError(at + "mode = " + std::to_string(mode) + " is not a valid mode code; valid: 0 walk, 1 run");
    if (side < 0 || side > 2)
      throw PlanError(at + "side = " + std::to_string(side) + " is not a valid side code; valid: 0 both, 1 left, 2 right");
    f.mode = mode == 1 ? Mode::run : Mode::walk;
    f.side = static_cast<Side>(side);
    if (v[10] != 0.0) f.region = Region{v[11], v[12], v[13], v[14]};
    steps.push_back(f);
  }
  return Plan(std::move(steps));
}

}  // namespace ismpc::fmi
