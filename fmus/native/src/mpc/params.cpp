#include "ismpc/mpc/params.hpp"

#include <cmath>

#include "ismpc/common/plan.hpp"

namespace ismpc::mpc {

int MpcParams::C() const { return static_cast<int>(std::nearbyint(control_horizon_s / delta_s)); }
int MpcParams::P() const { return static_cast<int>(std::nearbyint(preview_horizon_s / delta_s)); }

void MpcParams::validate() const {
  const std::pair<const char*, double> positive[] = {
      {"mass_kg", mass_kg}, {"delta_s", delta_s}, {"control_horizon_s", control_horizon_s},
      {"preview_horizon_s", preview_horizon_s}, {"zmp_box_x_m", zmp_box_x_m},
      {"zmp_box_y_m", zmp_box_y_m}, {"kin_box_x_m", kin_box_x_m}, {"kin_box_y_m", kin_box_y_m}};
  for (const auto& [name, value] : positive)
    if (!(value > 0)) throw ConfigError(std::string("mpc.") + name + " must be positive, got " + std::to_string(value));
  if (preview_horizon_s < control_horizon_s)
    throw ConfigError("mpc.preview_horizon_s must be >= mpc.control_horizon_s");
  if (f_min_N < 0) throw ConfigError("mpc.f_min_N must be >= 0, got " + std::to_string(f_min_N));
  if (max_footsteps < 1) throw ConfigError("mpc.max_footsteps must be >= 1");
  if (solver != "proxqp")
    throw ConfigError("mpc.solver '" + solver + "' is not available in the native MPC: proxqp only "
                      "(the other qpsolvers solvers are the Python core's, --controllers inprocess)");
}

}  // namespace ismpc::mpc
