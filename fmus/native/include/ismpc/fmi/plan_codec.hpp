// A footstep plan window as FMI scalars (ismpc/fmus/fmi/plan_codec.py): plan_count, then
// plan[i].<field> for i < N_PLAN, field by field in kPlanFields order (contiguous value
// references). Codes: mode 0 walk, 1 run; side 0 both, 1 left, 2 right.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "ismpc/common/plan.hpp"
#include "ismpc/fmi/slave.hpp"

namespace ismpc::fmi {

constexpr int kPlanSize = 12;
constexpr int kPlanFieldCount = 16;
extern const std::pair<const char*, Type> kPlanFields[kPlanFieldCount];

// Declares plan_count and the window's variables with the given causality.
void add_plan_variables(std::vector<Variable>& out, Causality causality);
// The values of one footstep's fields (16, in kPlanFields order).
void encode_footstep(const Footstep& f, double* values);
// The plan of the first `count` footsteps of values (16 per footstep); PlanError naming the
// bad variable.
Plan decode_plan(int count, const double* values);

}  // namespace ismpc::fmi
