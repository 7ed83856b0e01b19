# Paper section 9.1: HRP-4 running over tilted surfaces, a ramp rising by 8 deg and one falling
# by 8 deg placed across the path.
#
# Velocity-driven plan (section 6) with the paper's alpha = 0.4 m/s, T_bar = 0.7 s,
# L_bar = 0.3 m, L_max = 0.35 m; command 0.35 m/s, switched to 1.1 m/s before the first ramp
# and back to 0.35 m/s after the second. 0.35 m/s gives T = 0.77 s and L = 0.27 m (walking);
# 1.1 m/s gives T = 0.39 s and L = 0.429 m > L_max (running, 0.29 s support + 0.10 s flight).
# Section 9 covers running only (no double support on a tilted patch), so every footstep on
# a ramp is reached by a flight and left by a flight: the first running step starts at
# t = 4.08 s (x = 1.08 m), five running footsteps on the flat come before the first ramp, the
# last running step starts at t = 9.14 s, on the flat after the second ramp.
#
# The switch back comes at 9.2 s, early in the stance that starts at 9.14 s: the MPC then has
# that stance and the adaptation of the next landing to brake from 1.1 m/s to walking. At 9.0 s
# it came 0.04 s before a take-off, with the walking landing's footstep already in the swing:
# in PyBullet, after a high take-off QP-x turned infeasible there at 3 frictions of 5.
#
# Terrain: the ramps and the flat top between them are 0.858 m = 2 L long, with their edges
# half-way between the planned running footsteps, so each holds two footsteps with 0.10 m
# to spare at each end of the foot.
#   floor       x < 3.0085 m                z = 0
#   ramp up     x in [3.0085, 3.8665]       +8 deg, z = 0 -> 0.120584 m
#   top         x in [3.8665, 4.7245]       z = 0.120584 m
#   ramp down   x in [4.7245, 5.5825]       -8 deg, z = 0.120584 -> 0
#   floor       x > 5.5825 m                z = 0
#
# The robot's defaults, nothing tuned here. In flights the kinematic controller turns the sole
# targets against the measured base pitch (plant.flight_attitude_gain, 1 by default: the body
# pitching nose-up in the air after the up-ramp stance otherwise lands the next sole toe-up,
# heel first and early on the ramp).
#
# Criteria (what a correct gait meets and a broken one does not):
# - no_fall: walk, run over both ramps, decelerate back to walking, without a fall.
# - min_progress_m 8.0: the plan reaches x ~ 9 m by 16 s (1.1 m walking, 5.6 m running,
#   ~2.4 m walking after); a gait that falls on the ramps or never runs stays short of it.
# - max_speed_error_mps 0.2: over 8-16 s: the last running steps, the 1.1 -> 0.35 m/s
#   deceleration and walking; allows for the speed swing within each step (0.091 m/s on
#   the VH-IP model).
# - max_com_height_error_m 0.14: max |CoM z - (z_z + h)|, the reference of eq. (11) (on a ramp
#   h above the ramp under the CoM, README "MPC"): the
#   running bounce around it reaches 0.089 m on the VH-IP model itself; 5 cm more for the
#   physics. A collapsing or stumbling robot exceeds it.
name: run_ramps
robot: hrp4
duration_s: 16.0
com_height_m: 0.70

terrain:
  patches:
    - {x_m: [-1.0, 3.0085], y_m: [-1.0, 1.0], z_m: 0.0}
    - {x_m: [3.8665, 4.7245], y_m: [-1.0, 1.0], z_m: 0.120584}
    - {x_m: [5.5825, 14.0], y_m: [-1.0, 1.0], z_m: 0.0}
  ramps:
    - {x_m: [3.0085, 3.8665], y_m: [-1.0, 1.0], z_m: 0.0, slope_deg: 8.0}
    - {x_m: [4.7245, 5.5825], y_m: [-1.0, 1.0], z_m: 0.120584, slope_deg: -8.0}

command:
  - {t_s: 0.0, vx_mps: 0.35}
  - {t_s: 4.0, vx_mps: 1.1}
  - {t_s: 9.2, vx_mps: 0.35}
planner:
  alpha: 0.4
  T_bar_s: 0.7
  L_bar_m: 0.3
  L_max_m: 0.35
  max_command_accel_mps2: 0    # the paper's plan: the command's steps are planned at once

criteria:
  no_fall: true
  min_progress_m: 8.0
  max_speed_error_mps: 0.2
  max_com_height_error_m: 0.14
