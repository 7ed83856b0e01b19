// Heel lift of the rear foot in late double support before a step down or in a deep crouch
// (toe-off): the C++ twin of ismpc/fmus/kinematics/toe_off.py (its docstring explains when the
// heel may lift: once the MPC's ZMP has passed the rear toe edge).
#pragma once

#include <optional>
#include <utility>

#include "ismpc/kinematics/swing.hpp"
#include "ismpc/kinematics/types.hpp"

namespace ismpc::kinematics {

constexpr double kHeelLiftMaxRad = 0.30;  // largest heel lift
constexpr double kStepDownMinM = 0.01;    // smallest drop that counts as a step down

// Heel lift at t_s (rad): 0 at start_s, max_rad at end_s, smoothstep in between.
double heel_lift_rad(double t_s, double start_s, double end_s, double max_rad = kHeelLiftMaxRad);
// The sole pose with its heel lifted by lift_rad about its toe edge (foot_length_m long sole).
FootPose pivot_on_toe(const FootPose& pose, double lift_rad, double foot_length_m);
// Heel-lifted pose at t_s and its rate of (x, y, z, yaw, slope) (m/s, rad/s).
std::pair<FootPose, Vector5d> heel_lift_motion(const FootPose& pose, double t_s, double start_s, double end_s,
                                               double foot_length_m, double max_rad = kHeelLiftMaxRad);
// Instant (s) in the double support [start_s, end_s] at which the ZMP, sliding linearly from the
// rear sole centre to the front footstep (x, y in m), passes the rear sole's toe edge; none when
// it stays on the rear sole.
std::optional<double> heel_lift_start_s(const FootPose& rear, double front_x_m, double front_y_m, double start_s,
                                        double end_s, double foot_length_m);
// Whether the CoM moving from a tread at from_z_m onto one at to_z_m (m) steps down.
bool steps_down(double from_z_m, double to_z_m);
// Whether the CoM at com_z_m ends the double support less than below_m over the rear tread.
bool crouched(double rear_z_m, double com_z_m, double below_m);

}  // namespace ismpc::kinematics
