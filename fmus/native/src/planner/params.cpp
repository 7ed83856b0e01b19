#include "ismpc/planner/params.hpp"

#include <cmath>
#include <sstream>

namespace ismpc::planner {

namespace {

std::string number(double v) {
  std::ostringstream out;
  out.precision(17);
  out << v;
  return out.str();
}

void require(bool ok, const std::string& message) {
  if (!ok) throw ConfigError(message);
}

}  // namespace

void PlannerParams::validate() const {
  const std::pair<const char*, double> positive[] = {
      {"alpha", alpha},
      {"T_bar_s", T_bar_s},
      {"L_max_m", L_max_m},
      {"foot_distance_m", foot_distance_m},
      {"foot_length_m", foot_length_m},
      {"foot_width_m", foot_width_m},
      {"com_height_m", com_height_m},
      {"min_com_height_m", min_com_height_m},
      {"initial_double_support_s", initial_double_support_s},
      {"preview_horizon_s", preview_horizon_s}};
  for (const auto& [name, value] : positive)
    require(std::isfinite(value) && value > 0,
            std::string("planner.") + name + " must be a positive number, got " + number(value));
  require(L_bar_m >= 0, "planner.L_bar_m must be >= 0, got " + number(L_bar_m));
  require(double_support_fraction > 0.0 && double_support_fraction < 1.0,
          "planner.double_support_fraction must be in (0, 1) (the paper uses 0.2 .. 0.4), got " +
              number(double_support_fraction));
  require(head_clearance_m >= 0,
          "planner.head_clearance_m must be >= 0, got " + number(head_clearance_m));
  require(!(min_com_height_m > com_height_m),
          "planner.min_com_height_m (" + number(min_com_height_m) +
              ") must not exceed planner.com_height_m (" + number(com_height_m) + ")");
  require(overhang_margin_steps >= 0,
          "planner.overhang_margin_steps must be an integer >= 0, got " +
              std::to_string(overhang_margin_steps));
  require(first_support_side != Side::both,
          "planner.first_support_side must be 'left' or 'right'");
  require(max_step_height_m > 0,
          "planner.max_step_height_m must be a positive number, got " + number(max_step_height_m));
  require(friction_coefficient > 0, "planner.friction_coefficient must be a positive number, got " +
                                        number(friction_coefficient));
  require(std::isfinite(max_command_accel_mps2) && max_command_accel_mps2 >= 0,
          "planner.max_command_accel_mps2 must be a number >= 0 (m/s^2; 0: no limit), got " +
              number(max_command_accel_mps2));
  require(time_quantum_s >= 0, "planner.time_quantum_s must be >= 0, got " + number(time_quantum_s));
}

}  // namespace ismpc::planner
