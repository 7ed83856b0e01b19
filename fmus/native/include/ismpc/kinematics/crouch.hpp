// Forward lean of the chest in a crouch (ismpc/fmus/kinematics/crouch.py: why the upper body
// leans, and the plan's reference CoM height it follows).
#pragma once

#include "ismpc/common/plan.hpp"
#include "ismpc/kinematics/params.hpp"

namespace ismpc::kinematics {

void validate(const CrouchLean& lean);  // ConfigError unless start_m > full_m and max_rad >= 0
// Forward chest lean (rad) for a reference CoM height h_m (m).
double lean_rad(const CrouchLean& lean, double h_m);
// Reference CoM height over the ZMP (m) at t_s in step step_index: h^j in the single support,
// linear from h^j to h^{j+1} over the transition (the MPC's timeline).
double plan_height_m(const Plan& plan, int step_index, double t_s);

}  // namespace ismpc::kinematics
